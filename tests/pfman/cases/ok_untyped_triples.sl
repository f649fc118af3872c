// expect-ok
// (a, b, c) takes the type its context gives (other RSL compilers accept it).
surface triples(color ambientColor = (0, 0, 0), incandescence = (0.1, 0.2, 0.3);
                vector offset = (0, 0, 1); float k = 0.5)
{
    color diff = (1, 1, 1);
    point centre = (floor(xcomp(P) + 0.5), floor(ycomp(P) + 0.5), floor(zcomp(P) + 0.5));
    vector v = (P - centre) + offset * (k, k, 1);
    float w = (1, 2, 3) . v;
    if (s > k)
        Ci = (0, 1, 0);
    else
        Ci = diff * (1, 0, 0) + ambientColor + incandescence * w;
    Oi = Os;
}
