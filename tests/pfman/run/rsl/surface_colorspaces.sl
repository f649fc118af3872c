// Colours written in other spaces, and ctransform between spaces.
// run: spaces
// oracle: surface_colorspaces
// tolerance: 5e-6 5e-6
surface spaces(output varying color hsv = 0; output varying color hsl = 0;
               output varying color to_hsv = 0; output varying color to_hsl = 0;
               output varying color xyz = 0; output varying color yiq = 0;
               output varying color xyY = 0; output varying color round_trip = 0;
               output varying color hsv_to_hsl = 0)
{
    hsv = color "hsv" (s, 0.3 + 0.5 * t, 0.8);
    hsl = color "hsl" (s, 0.6, 0.2 + 0.6 * t);
    color c = color(s, t, 1 - s * t);
    to_hsv = ctransform("hsv", c);
    to_hsl = ctransform("rgb", "hsl", c);
    xyz = ctransform("XYZ", c);
    yiq = ctransform("YIQ", c);
    xyY = ctransform("xyY", c);
    round_trip = ctransform("YIQ", "rgb", ctransform("YIQ", c));
    hsv_to_hsl = ctransform("hsv", "hsl", hsv);
    Ci = 0;
    Oi = 1;
}
