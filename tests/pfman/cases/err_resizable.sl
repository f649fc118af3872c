// push and pop need a length known at compile time.
surface resizing(float k = 2)
{
    float a[] = {1};
    float fixed3[3] = {1, 2, 3};
    push(fixed3, 4);                  // error: 'push' needs an array declared resizable
    if (k > 1)
        push(a, 2);                   // error: 'push' inside a loop or a conditional
    uniform float i;
    for (i = 0; i < k; i += 1)
        push(a, i);                   // error: 'push' inside a loop or a conditional
    float b[];
    pop(b);                           // error: pop() of 'b', which is empty here
    float never[];                    // error: the size of 'never[]' must come from an array literal initialiser or from push()  // warning: unused variable 'never'
    Ci = a[0] + fixed3[0];
}
