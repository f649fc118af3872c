// expect-ok
// #include searches this file's folder, then the include paths (cases/include);
// a header included twice is guarded by #ifndef; macros with and without
// arguments, a line continuation, #if with defined() and arithmetic, #undef.
#include "pp_colors.h"
#include <pp_colors.h>
#define OCTAVES 4
#if defined(PP_COLORS_H) && OCTAVES * 2 == 8 && !defined(NOT_THERE)
#define SCALE 2.5
#elif OCTAVES > 2
#define SCALE nonsense
#else
#define SCALE nonsense
#endif
#ifdef PFMAN
#define WHO 1
#endif
#undef OCTAVES
#ifndef OCTAVES
#define OCTAVES 3
#endif

surface pp_include(float Kd = 0.8; color base = PALE)
{
    float i, f = 1, sum = 0;
    for (i = 0; i < OCTAVES; i += 1) {
        sum += snoise(P * f * SCALE) / f;
        f *= 2;
    }
    float band = PULSE(0.25, 0.75, s) * WHO;
    color c = mix(base, DEEP, ramp(LONG_SUM(sum, band, 0)));
    Oi = Os;
    Ci = Oi * c * Kd;
}
