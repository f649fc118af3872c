/* Colours and helpers for the preprocessor cases (written for the pfman tests). */
#ifndef PP_COLORS_H
#define PP_COLORS_H 1
#define PALE      color (0.25, 0.25, 0.35)
#define DEEP      color (0.05, 0.05, 0.26)
#define snoise(x) (2 * noise(x) - 1)
#define PULSE(a, b, x) (step((a), (x)) - step((b), (x)))
#define LONG_SUM(a, b, c) \
    ((a) + \
     (b) + (c))
float ramp(float x) { return clamp(x, 0, 1); }
#endif
