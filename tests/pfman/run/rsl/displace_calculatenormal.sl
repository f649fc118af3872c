// A bump displacement: P moves along N, and N = calculatenormal(P) is
// Du(P) ^ Dv(P): differences between neighbouring samples of the region
// (sim.neighbours), divided by du and dv.
// run: bumps Km=0.2 freq=7
// oracle: displacement_bumps
// tolerance: 2e-5 2e-5
displacement bumps(float Km = 0.1; float freq = 5)
{
    P += Km * sin(freq * s) * cos(freq * t) * normalize(N);
    N = calculatenormal(P);
}
