// What PixelFlow cannot do is refused with one error that names the feature
// and says why: once per feature, and the body's other problems are not
// reported (on PixelFlow they do not matter).
surface mirror(float Kr = 1)
{
    vector R = reflect(I, normalize(N));
    Ci = Kr * trace(P, R);                  // error: ray tracing is not available on PixelFlow: trace()
    Ci += Kr * trace(P, -R) + missing;
    Ci += occlusion(P, N, 16);              // error: ray tracing is not available on PixelFlow: occlusion()
    gather("illuminance", P, R, 0.1, 4) {   // error: ray tracing is not available on PixelFlow: gather
        Ci += 0.1;
    } else {
        Ci += 0.2;
    }
    bake("file.bake", s, t, Ci);            // error: bake() is not available on PixelFlow: a shader cannot write files
}
light raylight(float intensity = 1)
{
    vector Nf = faceforward(normalize(N), I);
    Cl = intensity * indirectdiffuse(P, Nf, 16);   // error: ray tracing is not available on PixelFlow: indirectdiffuse()
}
// A RenderMan built-in that pfman lacks is named as one.
surface lacking()
{
    N = bump(N, 1, 2);                      // error: 'bump' is a RenderMan built-in function that pfman does not provide
    Ci = wibble(1);                         // error: undefined function 'wibble'; declare external functions with 'extern'
}
