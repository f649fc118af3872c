// expect-ok
// `extern` in a function names a standard parameter it uses.
float facing()
{
    extern normal N;
    extern vector I;
    return -normalize(I) . normalize(N);
}
surface usesfacing() { Ci = facing(); Oi = Os; }
