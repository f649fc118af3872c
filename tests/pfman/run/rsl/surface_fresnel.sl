// fresnel() (both forms) and refract(), against Fresnel's equations.
// run: glassy eta=0.6667
// oracle: surface_fresnel
// tolerance: 2e-5 2e-5
surface glassy(float eta = 0.75;
               output varying float kr = 0; output varying float kt = 0;
               output varying vector refl = 0; output varying vector refr = 0;
               output varying float kr2 = 0; output varying vector bent = 0;
               output varying float tir = 0)
{
    vector In = normalize(I);
    normal Nf = faceforward(normalize(N), I);
    float Kt2;
    fresnel(In, Nf, eta, kr, kt, refl, refr);
    fresnel(In, Nf, 1 / eta, kr2, Kt2);
    bent = refract(In, Nf, eta);
    float r, tt;
    fresnel(In, Nf, 4, r, tt);      // from a dense medium: total reflection at wide angles
    tir = r;
    Ci = Kt2;
    Oi = 1;
}
