// A displacement moves P along the normal before the surface shades.
// run: ripples Km=0.05 freq=20
// oracle: displacement_ripples
// tolerance: 2e-6 2e-6
displacement ripples(float Km = 0.1; float freq = 10)
{
    normal Nn = normalize(N);
    P += Km * sin(freq * s) * Nn;
    N = Nn;
}
