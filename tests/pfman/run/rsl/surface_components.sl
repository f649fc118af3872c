// setcomp and its x/y/z forms, comp (also on a matrix), round,
// inversesqrt, ptlined, pow and mix on colours, arraylength, matrices.
// run: comps
// oracle: surface_components
// tolerance: 2e-6 2e-6
surface comps(output varying color c = 0; output varying point q = 0;
              output varying float r = 0; output varying float isq = 0;
              output varying float dist = 0; output varying color pc = 0;
              output varying color mc = 0; output varying float n = 0;
              output varying float m = 0; output varying float det = 0;
              output varying float ix = 0)
{
    c = color(s, t, 0.5);
    setcomp(c, 2, s + t);
    setcomp(c, 0, comp(c, 1) * 2);
    q = point(1, 2, 3);
    setxcomp(q, s);
    setycomp(q, xcomp(q) + t);
    setzcomp(q, zcomp(q) * ycomp(q));
    r = round(s * 5 - 2.3);
    isq = inversesqrt(t + 1);
    dist = ptlined(point(0, 0, 0), point(1, 1, 0), point(s, t * 2, 0.5));
    pc = pow(color(s, t, 0.5) + 0.1, 1.5);
    mc = mix(color(1, 0, 0), color(s, t, 1), t);
    float arr[5];
    n = arraylength(arr) + arraylength(c) ;
    uniform matrix M = matrix(2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4, 0, 1, 2, 3, 1);
    uniform matrix Mi = 1 / M;
    uniform matrix I4 = M * Mi;
    m = comp(M, 3, 1) * s + comp(I4, 1, 1) + comp(2 * M, 2, 2);
    det = determinant(M) + determinant(Mi) * t;
    varying matrix V = 1;
    setcomp(V, 3, 0, s);
    ix = comp(V, 3, 0) + comp(V, 0, 0);
    Ci = 0;
    Oi = 1;
}
