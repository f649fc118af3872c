// An imager adjusting gain and gamma per channel, then quantising: setcomp,
// comp, pow on a colour, floor, clamp; alpha fills the background.
// run: exposure gain=1.5 gamma=2.2
// oracle: imager_exposure
imager exposure(float gain = 1, gamma = 1, one = 255, min = 0, max = 255)
{
    color g = Ci * gain;
    Ci = pow(g, 1.0 / gamma);
    setcomp(Ci, 0, clamp(floor(one * comp(Ci, 0)), min, max));
    setcomp(Ci, 1, clamp(floor(one * comp(Ci, 1)), min, max));
    setcomp(Ci, 2, clamp(floor(one * comp(Ci, 2)), min, max));
    Oi = alpha;
}
