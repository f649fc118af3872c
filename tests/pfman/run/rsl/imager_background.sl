// An imager fills what the surfaces did not cover with a background colour.
// run: background bgcolor=0.2,0.3,0.9
// oracle: imager_background
imager background(color bgcolor = 1; float background = 1)
{
    Ci += (1 - alpha) * (bgcolor * background);
    Oi = 1;
    alpha = 1;
}
