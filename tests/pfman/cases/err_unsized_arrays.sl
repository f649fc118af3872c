// RenderMan's a[] arrays: pfman sizes every array at compile time, so the
// size comes from the initialiser; a function's array parameter needs one.
float first(float a[]) { return 1; }                    // error: an array parameter of a function needs a size
surface unsized(float weights[] = {0.25, 0.5, 0.25})
{
    float arr[] = {1, 2, 3};
    float pair[] = (4, 5, 6);
    float none[];                                       // error: the size of 'none[]' must come from an array literal  // warning: unused variable 'none'
    Ci = arr[2] * weights[2] + pair[1] + arr[3];        // error: index 3 is out of range for float[3]
}
