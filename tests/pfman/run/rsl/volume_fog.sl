// The standard fog volume shader: exponential fade to a background colour.
// run: fog distance=3 background=0.4,0.5,0.6
// oracle: volume_fog
volume fog(float distance = 1; color background = 0)
{
    float d = 1 - exp(-length(I) / distance);
    Ci = mix(Ci, background, d);
    Oi = mix(Oi, color(1, 1, 1), d);
}
