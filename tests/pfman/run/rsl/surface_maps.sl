// Texture memory lookups: a map's channel (map[1]), "fill" for a channel it
// lacks, "blur", a lat-long environment map, a shadow map with "samples",
// "blur" and "bias", and a map that is not in texture memory (its fill).
// run: maps
// textures: grid=make_grid sky=make_latlong occluder=make_shadow
// oracle: surface_maps
// tolerance: 1e-5 1e-5
surface maps(output varying float ch1 = 0; output varying color fill = 0;
             output varying color blur = 0; output varying color env = 0;
             output varying float sh = 0; output varying color missing = 0)
{
    float ss = s * 2, tt = t * 1.5 + 0.1;
    ch1 = float texture("grid"[1], ss, tt);
    fill = color texture("grid"[2], ss, tt, "fill", 0.5);
    blur = color texture("grid", ss, tt, "blur", 0.25);
    vector R = reflect(I, normalize(N));
    env = color environment("sky", R);
    sh = shadow("occluder", P, "samples", 4, "blur", 0.1, "bias", 0.01);
    missing = color texture("nothere", ss, tt, "fill", 0.25);
    Ci = 0;
    Oi = 1;
}
