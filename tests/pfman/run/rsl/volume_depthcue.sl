// The standard depthcue volume shader: depth() is the camera-space z between
// the frame's clipping planes (option "Clipping" of the frame).
// run: depthcue mindistance=0.2 maxdistance=0.5 background=0.1,0.2,0.3
// frame: spaces
// oracle: volume_depthcue
volume depthcue(float mindistance = 0, maxdistance = 1; color background = 0)
{
    float d = clamp((depth(P) - mindistance) / (maxdistance - mindistance), 0, 1);
    Ci = mix(Ci, background, d);
}
