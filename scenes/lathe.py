"""A lathe (surface of revolution) for sim.gl, and the profile of a bowling pin.

``draw_lathe(profile, segments)`` draws, with the current shader, the surface
swept by turning ``profile`` -- a list of (height y, radius r, slope dr/dy) --
around the y axis: one GL_QUAD_STRIP per pair of neighbouring profile points.
Vertex k of a ring is at angle a_k = 360 k / segments degrees, position
(-r cos a_k, y, r sin a_k) -- so s = 0.25 faces +z; its normal is
(-cos a_k, -dr/dy, sin a_k) (not normalised: the shaders normalise), its
texture coordinates (s, t) = (k / segments, the profile point's arc length from
the bottom / the whole length).  Angles come from ``sim.gl.hostmath.
sin_cos_degrees`` (the same bits on every CPU).

``bowling_pin(rings)``: the profile of a ten-pin, 15 units tall (one unit per
inch; about the regulation shape: 4.77 wide at 4.5 above the base, a 1.8 neck
at 10, a 2.55 head at 13.5), as a cubic Hermite spline through a few measured
points, sampled at ``rings`` + 1 heights, closed at the top.
"""
from __future__ import annotations

from sim.gl import GL_QUAD_STRIP, glBegin, glEnd, glNormal3f, glTexCoord2f, glVertex3f
from sim.gl.hostmath import sin_cos_degrees, sqrt

#: (height, diameter) of a ten-pin's profile, bottom to top (inches).
PIN_POINTS = ((0.0, 2.03), (0.75, 2.8), (2.25, 4.1), (4.5, 4.77), (6.75, 4.0),
              (8.6, 2.5), (10.0, 1.8), (11.75, 2.1), (13.5, 2.55), (14.4, 2.05),
              (14.85, 1.2), (15.0, 0.0))


def _hermite_profile(points, rings: int) -> list:
    """(y, r, dr/dy) at ``rings`` + 1 heights spaced evenly in y: a cubic
    Hermite spline through ``points`` (height, radius), with Catmull-Rom
    slopes (one-sided at the ends)."""
    ys = [p[0] for p in points]
    rs = [p[1] for p in points]
    n = len(points)
    slopes = []
    for i in range(n):
        a, b = max(i - 1, 0), min(i + 1, n - 1)
        slopes.append((rs[b] - rs[a]) / (ys[b] - ys[a]))
    out = []
    top = ys[-1]
    for j in range(rings + 1):
        y = top * j / rings
        i = min(max(k for k in range(n - 1) if ys[k] <= y), n - 2)
        h = ys[i + 1] - ys[i]
        u = (y - ys[i]) / h
        u2 = u * u                     # products, not **: no libm pow on the way
        u3 = u2 * u
        h00, h10 = 2 * u3 - 3 * u2 + 1, u3 - 2 * u2 + u
        h01, h11 = -2 * u3 + 3 * u2, u3 - u2
        r = h00 * rs[i] + h10 * h * slopes[i] + h01 * rs[i + 1] + h11 * h * slopes[i + 1]
        d00, d10 = 6 * u2 - 6 * u, 3 * u2 - 4 * u + 1
        d01, d11 = -6 * u2 + 6 * u, 3 * u2 - 2 * u
        dr = (d00 * rs[i] + d01 * rs[i + 1]) / h + d10 * slopes[i] + d11 * slopes[i + 1]
        out.append((y, max(r, 0.0), dr))
    return out


def bowling_pin(rings: int = 24) -> list:
    """The pin's profile (module doc): [(y, radius, dr/dy)]."""
    return _hermite_profile([(y, d / 2) for y, d in PIN_POINTS], rings)


def draw_lathe(profile, segments: int = 32) -> None:
    """Draw the surface of revolution of ``profile`` (module doc)."""
    lengths = [0.0]
    for (y0, r0, _), (y1, r1, _) in zip(profile, profile[1:]):
        lengths.append(lengths[-1] + sqrt((y1 - y0) * (y1 - y0) + (r1 - r0) * (r1 - r0)))
    total = lengths[-1]
    ring = [sin_cos_degrees(360.0 * k / segments) for k in range(segments + 1)]
    for j in range(len(profile) - 1):
        glBegin(GL_QUAD_STRIP)
        for k, (sin_a, cos_a) in enumerate(ring):
            for y, r, dr, arc in ((*profile[j + 1], lengths[j + 1]), (*profile[j], lengths[j])):
                glNormal3f(-cos_a, -dr, sin_a)
                glTexCoord2f(k / segments, arc / total)
                glVertex3f(-r * cos_a, y, r * sin_a)
        glEnd()
