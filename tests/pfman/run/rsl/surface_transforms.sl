// Coordinate systems: transform, vtransform, ntransform (to a space, between
// two spaces, by a matrix), spaced constructors (varying and as a parameter
// default), a projective space, a matrix in a space; uniform and varying.
// The frame's matrices are rsl_oracles.FRAMES["spaces"].
// run: xforms
// frame: spaces
// oracle: surface_transforms
// tolerance: 1e-5 1e-5
surface xforms(point from = point "shader" (1, 0.5, 2);
               output varying point pw = 0; output varying point ps = 0;
               output varying vector vw = 0; output varying normal nw = 0;
               output varying point pscr = 0; output varying point pc = 0;
               output varying point pm = 0; output varying point fr = 0;
               output varying point uni = 0; output varying float mw = 0)
{
    pw = transform("world", P);
    ps = transform("shader", "world", P);
    vw = vtransform("world", I);
    nw = ntransform("world", N);
    pscr = transform("screen", P);
    pc = point "shader" (s, t, 1);
    uniform matrix M = (1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0.5, 0.25, 0, 1);
    pm = transform(M, P);
    fr = from;
    uni = transform("world", from);
    mw = comp(matrix "world" 1, 3, 2);
    Ci = 0;
    Oi = 1;
}
