// An area light's sample point P and normal N (given with its uniforms) light
// a Lambert surface: illuminate(P, N, PI/2) lights the half-space N faces.
// run: lambert Kd=0.9
// lights: corpus:ambientlight intensity=0.1 | this:patch intensity=4 P=0.5,-0.5,0.5 N=0,0.6,0.8
// oracle: surface_lambert
// tolerance: 1e-5 1e-5
light patch(float intensity = 1; color lightcolor = 1)
{
    N = normalize(N);
    illuminate(P, N, PI / 2)
        Cl = intensity * lightcolor * (N . normalize(L)) / (L . L);
}

surface lambert(float Kd = 1)
{
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Cs * (0.5 * ambient() + Kd * diffuse(Nf));
}
