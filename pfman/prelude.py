"""Built-ins written in the shading language itself.

Contract: ``source(name, variant) -> (function name, RSL source)`` gives the
definition of one built-in for one variant of its arguments (see
``variant_of``); pfman.check_builtins parses it once per compile, checks it
like a user function, and the call inlines it (pfman.lower).  So these
built-ins cost exactly the operations they run -- their cycles come out of
the cost table through the instructions of those operations -- and uniform
arguments make them run on the host.  They are our own definitions, written
from the RenderMan Interface Specification's descriptions (RI 3.2, chapter
15) and the published formulas cited at each one.

Names: every function is ``__pf_<builtin>[_<variant>]``; users cannot define
names that start with a built-in's name and ``__pf_``, so they never clash.

Derivatives (Du, Dv: pfman.neighbours) are differences between neighbouring
samples of the region, divided by ``du`` / ``dv``; the functions here that
use them (calculatenormal, area, Deriv, filterstep) follow the RenderMan
definitions in terms of Du and Dv.
"""
from __future__ import annotations

from fractions import Fraction

PREFIX = "__pf_"

# ---------------------------------------------------------------- plain functions
#: The shared body of both fresnel forms (see _FIXED's comment).
_FRESNEL = """    vector In = normalize(I);
    normal Nn = normalize(N);
    float cosi = -(In . Nn);
    float sint2 = eta * eta * (1 - cosi * cosi);
    float cost = sqrt(max(1 - sint2, 0));
    float rs = (eta * cosi - cost) / (eta * cosi + cost);
    float rp = (cosi - eta * cost) / (cosi + eta * cost);
    Kr = sint2 > 1 ? 1 : 0.5 * (rs * rs + rp * rp);
    Kt = 1 - Kr;
"""

_FIXED = {
    # RI 3.2 15.1: inversesqrt(x) = 1/sqrt(x)
    "inversesqrt": "float {f}(float x) {{ return 1 / sqrt(x); }}",
    # nearest integer, halves upward
    "round": "float {f}(float x) {{ return floor(x + 0.5); }}",
    # RI 15.3: calculatenormal(p) = Du(p) ^ Dv(p)
    "calculatenormal": "normal {f}(float p[3]) {{ return normal (Du(p) ^ Dv(p)); }}",
    # RI 15.3: area(p) = length(Du(p)*du ^ Dv(p)*dv)
    "area": "float {f}(float p[3]) {{ return length((Du(p) * du) ^ (Dv(p) * dv)); }}",
    # RI 15.1: Deriv(num, den) = Du(num)/Du(den) + Dv(num)/Dv(den)
    "Deriv_float": "float {f}(float num; float den) {{ return Du(num) / Du(den) + Dv(num) / Dv(den); }}",
    "Deriv_triple": "vector {f}(float num[3]; float den) {{ return vector (Du(num) / Du(den) + Dv(num) / Dv(den)); }}",
    # RI 15.3: the distance from q to the segment p0-p1
    "ptlined": """float {f}(float p0[3]; float p1[3]; float q[3])
{{
    vector d = p1 - p0;
    float len2 = d . d;
    float u = len2 > 0 ? clamp(((q - p0) . d) / len2, 0, 1) : 0;
    return length(q - (p0 + u * d));
}}""",
    # RI 15.3: refract(I, N, eta): eta*I - (eta*(I.N) + sqrt(k))*N with
    # k = 1 - eta^2 (1 - (I.N)^2); the zero vector when k < 0 (total reflection)
    "refract": """vector {f}(float I[3]; float N[3]; float eta)
{{
    float IdotN = I . N;
    float k = 1 - eta * eta * (1 - IdotN * IdotN);
    return k < 0 ? vector(0, 0, 0) : eta * I - (eta * IdotN + sqrt(max(k, 0))) * N;
}}""",
    # Fresnel's equations for unpolarised light (Hecht, Optics, 4.42-4.43):
    # cos(i) = -I.N (I and N normalised), sin^2(t) = eta^2 (1 - cos^2(i)),
    # r_s = (eta cos i - cos t)/(eta cos i + cos t), r_p = (cos i - eta cos t)/(cos i + eta cos t),
    # Kr = (r_s^2 + r_p^2)/2, Kt = 1 - Kr; total reflection: Kr = 1, Kt = 0.
    "fresnel_2": """void {f}(float I[3]; float N[3]; float eta; output float Kr; output float Kt)
{{
""" + _FRESNEL + "}}",
    "fresnel_4": """void {f}(float I[3]; float N[3]; float eta; output float Kr; output float Kt;
               output vector R; output vector T)
{{
""" + _FRESNEL + """    R = reflect(In, Nn);
    T = sint2 > 1 ? vector(0, 0, 0) : eta * In + (eta * cosi - cost) * Nn;
}}""",
    # RI 15.3: depth(p) = the camera-space z of p, 0 at the near and 1 at the
    # far clipping plane (option "Clipping")
    "depth": """float {f}(float p[3])
{{
    uniform float clip[2] = {{0, 1}};
    option("Clipping", clip);
    return (zcomp(transform("camera", p)) - clip[0]) / (clip[1] - clip[0]);
}}""",
    # A box-filtered step (RI 15.1: "filterstep ... the step function convolved
    # with a filter"; the box is our choice of filter): the fraction of
    # [x - w/2, x + w/2] at or above the edge, w = the filter width of x
    # (|Du(x) du| + |Dv(x) dv|, times the "width" option) or x2 - x1.
    "filterstep_1": """float {f}(float edge; float x; float width)
{{
    float w = max((abs(Du(x) * du) + abs(Dv(x) * dv)) * width, 1e-6);
    return clamp((x + w / 2 - edge) / w, 0, 1);
}}""",
    "filterstep_2": """float {f}(float edge; float x1; float x2; float width)
{{
    float w = max(abs(x2 - x1) * width, 1e-6);
    return clamp(((x1 + x2) / 2 + w / 2 - edge) / w, 0, 1);
}}""",
}

# ---------------------------------------------------------------- colour spaces
#: CIE XYZ of linear RGB with Rec. 709 primaries and white D65 (ITU-R BT.709),
#: and NTSC YIQ (FCC 1953 coefficients): matrices applied to (r, g, b).
RGB_TO_XYZ = ((0.412453, 0.357580, 0.180423), (0.212671, 0.715160, 0.072169),
              (0.019334, 0.119193, 0.950227))
RGB_TO_YIQ = ((0.299, 0.587, 0.114), (0.596, -0.274, -0.322), (0.211, -0.523, 0.312))
COLOR_SPACES = ("rgb", "hsv", "hsl", "xyz", "XYZ", "xyY", "YIQ")


def _inverse3(m):
    """The exact inverse of a 3x3 matrix of decimals (Fractions)."""
    a = [[Fraction(str(x)) for x in row] for row in m]
    det = (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
           - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
           + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    cof = [[(a[(j + 1) % 3][(i + 1) % 3] * a[(j + 2) % 3][(i + 2) % 3]
             - a[(j + 1) % 3][(i + 2) % 3] * a[(j + 2) % 3][(i + 1) % 3]) for j in range(3)]
           for i in range(3)]
    return tuple(tuple(cof[i][j] / det for j in range(3)) for i in range(3))


def _times(m, c: str) -> str:
    rows = [" + ".join(f"{float(m[i][j])!r} * comp({c}, {j})" for j in range(3)) for i in range(3)]
    return "color(" + ", ".join(rows) + ")"


_TO_RGB = {
    # Smith (1978), "Color gamut transform pairs": hue in [0, 1), six sectors
    "hsv": """    float h = comp(c, 0), sat = comp(c, 1), val = comp(c, 2);
    float h6 = (h - floor(h)) * 6;
    float i = floor(h6), f = h6 - i;
    float p = val * (1 - sat), q = val * (1 - sat * f), t = val * (1 - sat * (1 - f));
    return i < 1 ? color(val, t, p) : i < 2 ? color(q, val, p) : i < 3 ? color(p, val, t)
         : i < 4 ? color(p, q, val) : i < 5 ? color(t, p, val) : color(val, p, q);""",
    # hsl: Smith's hexcone with lightness (Foley et al. 13.3.5)
    "hsl": """    float h = comp(c, 0), sat = comp(c, 1), l = comp(c, 2);
    float m2 = l <= 0.5 ? l * (1 + sat) : l + sat - l * sat;
    float m1 = 2 * l - m2;
    float h6 = (h - floor(h)) * 6;
    float i = floor(h6), f = h6 - i;
    float up = m1 + (m2 - m1) * f, down = m2 - (m2 - m1) * f;
    return i < 1 ? color(m2, up, m1) : i < 2 ? color(down, m2, m1) : i < 3 ? color(m1, m2, up)
         : i < 4 ? color(m1, down, m2) : i < 5 ? color(up, m1, m2) : color(m2, m1, down);""",
    "xyz": "    return " + _times(_inverse3(RGB_TO_XYZ), "c") + ";",
    "xyY": """    float x = comp(c, 0), y = comp(c, 1), Y = comp(c, 2);
    color XYZ = y == 0 ? color(0, 0, 0) : color(x * Y / y, Y, (1 - x - y) * Y / y);
    return """ + _times(_inverse3(RGB_TO_XYZ), "XYZ") + ";",
    "YIQ": "    return " + _times(_inverse3(RGB_TO_YIQ), "c") + ";",
}
_TO_RGB["XYZ"] = _TO_RGB["xyz"]

_FROM_RGB = {
    "hsv": """    float r = comp(c, 0), g = comp(c, 1), b = comp(c, 2);
    float hi = max(max(r, g), b), lo = min(min(r, g), b), delta = hi - lo;
    float sat = hi > 0 ? delta / hi : 0;
    float h = delta == 0 ? 0 : r == hi ? (g - b) / delta : g == hi ? 2 + (b - r) / delta
            : 4 + (r - g) / delta;
    h = h / 6;
    return color(h < 0 ? h + 1 : h, sat, hi);""",
    "hsl": """    float r = comp(c, 0), g = comp(c, 1), b = comp(c, 2);
    float hi = max(max(r, g), b), lo = min(min(r, g), b), delta = hi - lo;
    float l = (hi + lo) / 2;
    float sat = delta == 0 ? 0 : l <= 0.5 ? delta / (hi + lo) : delta / (2 - hi - lo);
    float h = delta == 0 ? 0 : r == hi ? (g - b) / delta : g == hi ? 2 + (b - r) / delta
            : 4 + (r - g) / delta;
    h = h / 6;
    return color(h < 0 ? h + 1 : h, sat, l);""",
    "xyz": "    return " + _times(RGB_TO_XYZ, "c") + ";",
    "xyY": """    color XYZ = """ + _times(RGB_TO_XYZ, "c") + """;
    float sum = comp(XYZ, 0) + comp(XYZ, 1) + comp(XYZ, 2);
    return sum == 0 ? color(0, 0, 0) : color(comp(XYZ, 0) / sum, comp(XYZ, 1) / sum, comp(XYZ, 1));""",
    "YIQ": "    return " + _times(RGB_TO_YIQ, "c") + ";",
}
_FROM_RGB["XYZ"] = _FROM_RGB["xyz"]


def _color_conversion(f: str, space: str, to_rgb: bool) -> str:
    body = (_TO_RGB if to_rgb else _FROM_RGB)[space]
    return f"color {f}(color c)\n{{\n{body}\n}}"


# ---------------------------------------------------------------- splines
#: RenderMan's spline bases (RI 3.2, RiBasis): the matrix M of
#: P(u) = [u^3 u^2 u 1] M [P0 P1 P2 P3]^T and the step between segments.
#: "linear" (our form of PRMan's linear basis) interpolates P1..P2 and, like
#: catmull-rom, ignores the first and last knot.
SPLINE_BASES = {
    "catmull-rom": ((Fraction(1, 2),
                     ((-1, 3, -3, 1), (2, -5, 4, -1), (-1, 0, 1, 0), (0, 2, 0, 0))), 1),
    "bspline": ((Fraction(1, 6),
                 ((-1, 3, -3, 1), (3, -6, 3, 0), (-3, 0, 3, 0), (1, 4, 1, 0))), 1),
    "bezier": ((1, ((-1, 3, -3, 1), (3, -6, 3, 0), (-3, 3, 0, 0), (1, 0, 0, 0))), 3),
    "hermite": ((1, ((2, 1, -2, 1), (-3, -2, 3, -1), (0, 1, 0, 0), (1, 0, 0, 0))), 2),
    "power": ((1, ((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1))), 4),
    "linear": ((1, ((0, 0, 0, 0), (0, 0, 0, 0), (0, -1, 1, 0), (0, 1, 0, 0))), 1),
}
SPLINE_BASES["catrom"] = SPLINE_BASES["catmull-rom"]
SPLINE_BASES["b-spline"] = SPLINE_BASES["bspline"]


def spline_segments(basis: str, knots: int) -> int | None:
    """Segments of a ``basis`` spline with ``knots`` knots; None if the count
    is not 4 + step * k."""
    _, step = SPLINE_BASES[basis]
    if knots < 4 or (knots - 4) % step:
        return None
    return (knots - 4) // step + 1


def spline_coefficient(basis: str, row: int, column: int) -> Fraction:
    (scale, rows), _ = SPLINE_BASES[basis]
    return Fraction(scale) * rows[row][column]


def _spline(f: str, basis: str, knots: int, element: str, uniform: bool) -> str:
    """``element f(float x; element k[knots])``: the segment of x (x clamped to
    [0, 1], the segments evenly spaced), then P(u) = sum_c w_c(u) k[seg*step + c]
    with the basis weights w_c(u) = sum_r M[r][c] u^(3-r) (Horner in u; a
    weight that is 0 for every u and its knot are left out), one knot read at
    a time (a varying x picks it: a table lookup, or an indexed load for
    varying knots)."""
    _, step = SPLINE_BASES[basis]
    nseg = spline_segments(basis, knots)
    lines = []
    first = True
    for c in range(4):
        coefficients = [spline_coefficient(basis, r, c) for r in range(4)]
        if not any(coefficients):
            continue
        top = next(r for r, a in enumerate(coefficients) if a)   # Horner from the top nonzero
        weight = repr(float(coefficients[top]))
        for a in coefficients[top + 1:]:                          # ((a0 u + a1) u + a2) u + a3
            weight = f"({weight}) * u" + (f" + {float(a)!r}" if a else "")
        lines.append(f"    float w{c} = {weight};")
        update = "=" if first else "+="
        lines.append(f"    p {update} w{c} * k[seg * {step} + {c}];")
        first = False
    detail = "uniform " if uniform else ""         # uniform knots stay on the host (a table)
    body = "\n".join(lines)
    return f"""{element} {f}(float x; {detail}{element} k[{knots}])
{{
    float u = clamp(x, 0, 1) * {nseg};
    float seg = min(floor(u), {nseg - 1});
    u = u - seg;
    {element} p;
{body}
    return p;
}}"""


# ---------------------------------------------------------------- lookup
def name_of(builtin: str, variant: str = "") -> str:
    cleaned = "".join(ch if ch.isalnum() else "_" for ch in variant.replace(">", "_to_"))
    return f"{PREFIX}{builtin}" + (f"_{cleaned}" if cleaned else "")


def definition(builtin: str, variant: str = "") -> tuple:
    """(function name, RSL source, [(builtin, variant) it calls]) of
    ``builtin`` for ``variant``:

    * the plain functions: variant "" (or the key suffix: Deriv "float" /
      "triple", fresnel "2" / "4", filterstep "1" / "2");
    * ``ctransform``: "FROM>TO" (colour space names);
    * ``spline``: "BASIS:KNOTS:TYPE:DETAIL", TYPE float, color, point, vector or
      normal, DETAIL "uniform" (every knot uniform: they stay on the host) or
      "varying"."""
    f = name_of(builtin, variant)
    if builtin == "ctransform":
        source_space, target = variant.split(">")
        if source_space == target or {source_space, target} == {"xyz", "XYZ"}:
            return f, f"color {f}(color c) {{ return c; }}", []
        if source_space == "rgb":
            return f, _color_conversion(f, target, to_rgb=False), []
        if target == "rgb":
            return f, _color_conversion(f, source_space, to_rgb=True), []
        first, second = (("ctransform", f"{source_space}>rgb"), ("ctransform", f"rgb>{target}"))
        text = f"color {f}(color c) {{ return {name_of(*second)}({name_of(*first)}(c)); }}"
        return f, text, [first, second]
    if builtin == "spline":
        basis, knots, element, detail = variant.split(":")
        return f, _spline(f, basis, int(knots), element, detail == "uniform"), []
    key = builtin if not variant else f"{builtin}_{variant}"
    return f, _FIXED[key].format(f=f), []
