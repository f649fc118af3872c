// Du, Dv, Deriv, area and filterstep on the samples of a region.
// run: derivs
// oracle: surface_derivatives
// tolerance: 2e-5 2e-5
// region: 8 4
surface derivs(output varying float du_ss = 0; output varying float dv_st = 0;
               output varying float deriv = 0; output varying float a = 0;
               output varying float fs = 0; output varying float fs2 = 0;
               output varying color dcol = 0)
{
    float ss = s * s;
    du_ss = Du(ss);
    dv_st = Dv(s * t);
    deriv = Deriv(ss * t, s + t);
    a = area(P);
    fs = filterstep(0.5, s);
    fs2 = filterstep(0.4, s, s + 0.25, "width", 2);
    dcol = Du(color(s, t, s * t)) + Dv(1.5);    // Dv of a uniform value is 0
    Ci = 0;
    Oi = 1;
}
