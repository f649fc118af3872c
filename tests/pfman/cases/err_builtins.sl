// Mistakes with the RenderMan built-ins: one clear error each.
surface misuse(string name = "map"; float k = 1)
{
    float f = spline("bezier", s, 1, 2, 3, 4, 5);          // error: a bezier spline needs 4 + 3k knots
    float g = spline("wobbly", s, 1, 2, 3, 4);             // error: unknown spline basis 'wobbly'
    float h = spline(name, s, 1, 2, 3, 4);                 // error: spline needs its basis as a string constant
    float i = spline(s, 1, color(1, 0, 0), 3, 4);          // error: spline knots must all be floats or all be triples
    setcomp(color(1, 0, 0), 0, 1);                         // error: setcomp writes its argument: pass a variable
    color c = 0;
    setcomp(c, 3, 1);                                      // error: component 3 is out of range (0 to 2)
    float fl = 1;
    setxcomp(fl, 1);                                       // error: 'setxcomp' sets a component of a color, point, vector or normal, not of float
    float r;
    option(name);                                          // error: 'option' takes 2 arguments, got 1
    printf("%f\n", s);                                     // error: 'printf' runs on the host, which computes only uniform values
    color tx = texture(name, s, t, "blur");                // error: texture: option 'blur' has no value
    color e = environment(name, s);                        // error: no version of 'environment' takes (string, float)
    color x = ctransform("cmyk", c);                       // error: unknown colour space 'cmyk'
    color y = color "lab" (1, 0, 0);                       // error: unknown colour space 'lab'
    matrix m = 1;
    varying matrix v = s;
    matrix w = v * m;                                      // error: a matrix product or inverse runs on the host, which computes uniform matrices only
    point p = m * P;                                       // error: '*' between matrix and point: a matrix takes + and - with a matrix
    float d = determinant(v);                              // error: 'determinant' runs on the host, which computes uniform matrices only
    float q = shadow(name, P, "samples", s);               // error: shadow: option 'samples' must be uniform
    color u = texture(name, s, t, "wobble", 1);            // warning: texture: unknown option 'wobble' is ignored
    Ci = f + g + h + i + r + fl + tx + e + x + y + comp(w, 0, 0) + p + d + q + u;
}
