// The shader types PixelFlow can run after visibility, in RenderMan style.
displacement ripples(float Km = 0.05; float freq = 20)
{
    P += Km * sin(freq * s) * normalize(N);
    N = normalize(N);
}

volume depthfog(float distance = 4; color background = (0.5, 0.6, 0.7))
{
    float d = 1 - exp(-length(I) / distance);
    Ci = mix(Ci, background, d);
    Oi = mix(Oi, color(1, 1, 1), d);
}

imager vignette(float strength = 0.5; float xres = 128; float yres = 64)
{
    float x = xcomp(P) / xres - 0.5, y = ycomp(P) / yres - 0.5;
    Ci *= 1 - strength * (x * x + y * y);
    Ci += (1 - alpha) * color(0.1, 0.1, 0.1);
    alpha = 1;
    Oi = 1;
}

light patch(float intensity = 1; color lightcolor = 1)
{
    N = normalize(N);
    illuminate(P, N, PI / 2)
        Cl = intensity * lightcolor * (N . normalize(L)) / (L . L);
}

light glow(float intensity = 0.2)
{
    Cl = intensity;
    L = 0;              // warning: 'L' set outside illuminate or solar has no effect
}
