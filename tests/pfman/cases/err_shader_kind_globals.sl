// Each shader type has RenderMan's standard parameters and no others (the
// ones a body uses that its kind lacks are one error, the rest in notes).
displacement d()
{
    P += Cs * 0.1;              // error: 'Cs' is not available in displacement shaders (it is a standard parameter of surface shaders)
    Ci = 0;                     // note: 'Ci' is not available either
    N = N + diffuse(N);                 // error: 'diffuse' sums over the lights and is only available in surface shaders
}
surface s1()
{
    Ci = alpha;                 // error: 'alpha' is not available in surface shaders (it is a standard parameter of imager shaders)
}
volume v()
{
    illuminance(P) {            // error: 'illuminance' is only allowed in surface shaders
        Ci += Cl;
    }
    P = 0;                      // error: cannot assign to 'P': it is a read-only standard parameter
}
imager i()
{
    illuminate(P) {             // error: 'illuminate' is only allowed in light shaders, not in imager shaders
        Ci = 0;
    }
    alpha = s;                  // error: 's' is not available in imager shaders
}
light l()
{
    x = L;                      // error: undefined name 'x'  // error: 'L' is only defined inside an illuminate or solar statement
    Cl = 1;
}
