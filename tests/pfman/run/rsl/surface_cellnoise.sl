// cellnoise: one value per unit cell; random(): a different number per
// pixel (varying) or one for all (uniform); noise and cellnoise of a colour
// or vector: one scalar per component at the offset argument.
// run: cells
// oracle: surface_cellnoise
// tolerance: 1e-4 0
surface cells(output varying float c1 = 0; output varying float c2 = 0;
              output varying float c3 = 0; output varying color cc = 0;
              output varying vector nv = 0; output varying float r = 0;
              output varying float r2 = 0; output varying float ru = 0)
{
    c1 = cellnoise(s * 7);
    c2 = cellnoise(s * 4, t * 3 - 1);
    c3 = cellnoise(P * 2.5);
    cc = color cellnoise(s * 3, t * 2);
    nv = vector noise(P * 1.7);
    r = random();
    r2 = random();
    uniform float u = random();
    ru = u;
    Ci = 0;
    Oi = 1;
}
