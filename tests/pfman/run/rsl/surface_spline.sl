// spline() with every basis, float and colour knots, a varying and a uniform
// position (the uniform one is computed on the host), knots as arguments
// and as an array (RenderMan's spline forms).
// run: splines at=0.3
// oracle: surface_splines
// tolerance: 2e-6 2e-6
surface splines(float at = 0.6;
                output varying float cr = 0; output varying float bs = 0;
                output varying float bz = 0; output varying float he = 0;
                output varying float li = 0; output varying float pw = 0;
                output varying color col = 0; output varying float arr = 0;
                output varying color var = 0; output varying float uni = 0)
{
    cr = spline(s, 0, 1, 4, 2, 8, 3);
    bs = spline("bspline", t, 1, 0, 2, -1, 3);
    bz = spline("bezier", s, 0, 2, -1, 1, 3, 0, 2);
    he = spline("hermite", s, 0, 1, 2, -1, 1, 0);
    li = spline("linear", s, 9, 1, 4, 2, 9);
    pw = spline("power", s, 1, -2, 3, 0.5);
    col = spline("catmull-rom", t, color(1, 0, 0), color(0, 1, 0), color(0, 0, 1),
                 (1, 1, 0), color 0.5);
    float knots[6] = {2, 0, 1, 3, 1, 2};
    arr = spline("bspline", s, knots);
    var = spline(s, color(s, 0, 0), color(0, t, 0), color(0, 0, 1), color(s, t, 1));
    uni = spline("catmull-rom", at, 0, 1, 4, 2, 8, 3);
    Ci = 0;
    Oi = 1;
}
