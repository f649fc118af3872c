// option, attribute, rendererinfo and textureinfo answer what the frame
// holds (pfman.environment); strings are uniform, on the host.
// run: queries
// frame: spaces
// textures: grid=make_grid
// oracle: surface_queries
surface queries(output varying color fmt = 0; output varying float clip = 0;
                output varying float found = 0; output varying float rate = 0;
                output varying color res = 0; output varying float ver = 0;
                output varying float strs = 0)
{
    float format[3], clipping[2] = {0, 0}, unknown = 7, rt, resolution[2], channels;
    string who = "", kind = "";
    found = option("Format", format) + option("Clipping", clipping)
          + rendererinfo("renderer", who) + option("NoSuchOption", unknown)
          + attribute("ShadingRate", rt);
    fmt = color(format[0], format[1], format[2]);
    clip = clipping[1] - clipping[0];
    rate = rt;
    textureinfo("grid", "resolution", resolution);
    textureinfo("grid", "channels", channels);
    textureinfo("grid", "type", kind);
    res = color(resolution[0], resolution[1], channels);
    float version[4];
    rendererinfo("version", version);
    ver = version[0] + unknown - 7;
    string both = concat(who, "-", kind);
    strs = match("^pf", who) + match("shadow", kind) + match("pfman-texture", both)
         + match("1.5", format("%.1f", 1.5)) + arraylength(version) + arraylength(format) + 3;
    Ci = 0;
    Oi = 1;
}
