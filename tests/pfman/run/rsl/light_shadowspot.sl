// A spot light whose shadow() map darkens part of a Lambert surface.
// run: lambert Kd=1
// lights: this:shadowspot intensity=12 shadowname="occluder" samples=4 blur=0.1 bias=0.01
// textures: occluder=make_shadow
// oracle: surface_lambert
// tolerance: 1e-5 1e-5
light shadowspot(float intensity = 1; color lightcolor = 1;
                 point from = point "shader" (0, 0, -2);
                 point to = point "shader" (0, 0, 1);
                 float coneangle = radians(60);
                 string shadowname = ""; float samples = 1; float blur = 0; float bias = 0)
{
    uniform vector A = (to - from) / length(to - from);
    illuminate(from, A, coneangle) {
        Cl = intensity * lightcolor / (L . L);
        if (shadowname != "")
            Cl *= 1 - shadow(shadowname, Ps, "samples", samples, "blur", blur, "bias", bias);
    }
}

surface lambert(float Kd = 1)
{
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Cs * (0.5 * ambient() + Kd * diffuse(Nf));
}
