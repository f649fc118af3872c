"""The host's side of the frame: what generated code asks the host about the
frame (pfman.environment) and computes there -- queries, strings, uniform
random numbers, coordinate-system transforms and matrices.

Contract (pfman.host re-exports these; generated code calls them as ``h.``):

* ``Context(env)``: one per stream generation (``CTX`` in generated code):
  the ``Environment``, a random generator seeded with ``env.seed`` (so a
  regenerated stream draws the same numbers), and ``printed`` (what printf
  printed, also written to stdout: the host prints when it generates).
* ``host_answer(name, ctx, count, is_string, *args)``: the ops of callee_kind
  "host" (pfman.lower_builtins): ``query_found`` / ``query_value`` (option,
  attribute, rendererinfo, textureinfo), ``concat``, ``format``, ``match``,
  ``printf``, ``random``.  ``ctx`` must be a Context: folding a parameter
  default at compile time (no frame yet) raises NotImplementedError, so such
  a default is not a constant.  pfman.host converts the answers to the op's
  type (``host_call``, ``transform``).
* ``transform_program(matrix, how)``: the exact recipe a transform of a
  point / vector / normal by ``matrix`` runs -- per output component the
  (coefficient, input component) terms with a nonzero coefficient, the
  translation, and whether to divide by w.  The host's ``transform`` and the
  PE's instructions (pfman.codegen_maps) both follow it, term by term in
  binary32, so a uniform and a varying transform give the same bits.
* matrices are 16 binary32 numbers, row by row; ``matmul`` and
  ``matrix_scale`` round each product and sum in binary32 in a fixed order
  (no BLAS); ``inverse`` is exact (Fractions) and rounded once per element;
  ``determinant`` likewise.

Formats (``format``, ``printf``): RenderMan's %f %d %s %c and %p (a point,
"x y z") and %m (a matrix); ``%%`` is a percent sign.
"""
from __future__ import annotations

import re
import sys
from fractions import Fraction

import numpy as np

from .environment import DEFAULT, IDENTITY, Environment

F32 = np.float32


class Context:
    """The host's state while one stream generation runs (module doc)."""

    def __init__(self, env: Environment | None = None):
        self.env = env if env is not None else DEFAULT
        self.state = (self.env.seed * 2654435761 + 1) & 0xFFFFFFFF or 1
        self.printed: list = []

    def next_random(self) -> float:
        """xorshift32 (Marsaglia 2003), 24 bits: a binary32 number in [0, 1)."""
        x = self.state
        x ^= (x << 13) & 0xFFFFFFFF
        x ^= x >> 17
        x ^= (x << 5) & 0xFFFFFFFF
        self.state = x
        return (x >> 8) / float(1 << 24)


def _context(ctx) -> Context:
    if not isinstance(ctx, Context):
        raise NotImplementedError("this needs the frame (a stream generation), not a constant")
    return ctx


def host_answer(name: str, ctx, count: int, is_string: bool, *args):
    """The raw value of a uniform op of callee_kind "host" (module doc) whose
    result has ``count`` numbers (or is a string); pfman.host converts it to
    the op's type."""
    ctx = _context(ctx)
    if name == "query_found":
        return 1 if _query(ctx.env, *args) is not None else 0
    if name == "query_value":
        return _fit(_query(ctx.env, *args), count, is_string)
    if name == "concat":
        return "".join(str(a) for a in args)
    if name == "format":
        return format_text(args[0], args[1:])
    if name == "match":
        return 1 if re.search(str(args[0]), str(args[1])) else 0
    if name == "printf":
        text = format_text(args[0], args[1:])
        ctx.printed.append(text)
        sys.stdout.write(text)
        return 0
    if name == "random":
        numbers = [ctx.next_random() for _ in range(count)]
        return numbers if count > 1 else numbers[0]
    raise NotImplementedError(f"no host function {name!r}")


def _query(env: Environment, what: str, *keys):
    if what == "textureinfo":
        return env.textureinfo(str(keys[0]), str(keys[1]))
    return {"option": env.option, "attribute": env.attribute,
            "rendererinfo": env.rendererinfo}[what](str(keys[0]))


def _fit(answer, count: int, is_string: bool):
    """A query's answer for an output of ``count`` numbers or a string (a
    longer answer is cut, a shorter one leaves the rest 0)."""
    if is_string:
        return str(answer)
    flat = list(np.asarray(answer, dtype=float).reshape(-1)) if not isinstance(answer, str) else [0]
    flat = (flat + [0.0] * count)[:count]
    return flat if count > 1 else flat[0]


def format_text(fmt, args) -> str:
    """RenderMan's printf/format formatting (module doc)."""
    out, k = [], 0
    items = list(args)
    pattern = re.compile(r"%(%|[-+ 0#]*\d*(?:\.\d+)?[fdisgecpm])")
    pos = 0
    fmt = str(fmt)
    for m in pattern.finditer(fmt):
        out.append(fmt[pos:m.start()])
        pos = m.end()
        spec = m.group(1)
        if spec == "%":
            out.append("%")
            continue
        arg = items[k] if k < len(items) else 0
        k += 1
        kind = spec[-1]
        if kind in "pm" or isinstance(arg, (np.ndarray, tuple, list)):
            flat = np.asarray(arg, dtype=float).reshape(-1)
            out.append(" ".join(f"{float(x):g}" for x in flat))
        elif kind == "s":
            out.append(str(arg))
        elif kind in "di":
            out.append(("%" + spec[:-1] + "d") % int(float(arg)))
        elif kind == "c":
            out.append(str(arg)[:1])
        else:
            out.append(("%" + spec) % float(arg))
    out.append(fmt[pos:])
    return "".join(out)


# ---------------------------------------------------------------- matrices
def _f(x) -> F32:
    return F32(float(x))


def matmul(a, b) -> tuple:
    """a * b (RenderMan: apply a, then b), binary32, each sum left to right."""
    a = [_f(x) for x in a]
    b = [_f(x) for x in b]
    out = []
    for r in range(4):
        for c in range(4):
            acc = a[4 * r] * b[c]
            for k in range(1, 4):
                acc = F32(acc + F32(a[4 * r + k] * b[4 * k + c]))
            out.append(float(acc))
    return tuple(out)


def _exact(m) -> list:
    return [[Fraction(float(m[4 * r + c])) for c in range(4)] for r in range(4)]


def inverse(m) -> tuple:
    """The inverse of matrix m, exact then rounded to binary32; a singular
    matrix gives all zeros (RenderMan leaves it undefined)."""
    a = _exact(m)
    inv = [[Fraction(int(r == c)) for c in range(4)] for r in range(4)]
    for col in range(4):
        pivot = next((r for r in range(col, 4) if a[r][col] != 0), None)
        if pivot is None:
            return tuple(0.0 for _ in range(16))
        a[col], a[pivot] = a[pivot], a[col]
        inv[col], inv[pivot] = inv[pivot], inv[col]
        p = a[col][col]
        a[col] = [x / p for x in a[col]]
        inv[col] = [x / p for x in inv[col]]
        for r in range(4):
            if r != col and a[r][col] != 0:
                f = a[r][col]
                a[r] = [x - f * y for x, y in zip(a[r], a[col])]
                inv[r] = [x - f * y for x, y in zip(inv[r], inv[col])]
    return tuple(float(F32(float(x))) for row in inv for x in row)


def determinant(m) -> float:
    """det(m), exact then rounded to binary32."""
    a = _exact(m)
    det = Fraction(1)
    for col in range(4):
        pivot = next((r for r in range(col, 4) if a[r][col] != 0), None)
        if pivot is None:
            return 0.0
        if pivot != col:
            a[col], a[pivot] = a[pivot], a[col]
            det = -det
        det *= a[col][col]
        for r in range(col + 1, 4):
            f = a[r][col] / a[col][col]
            a[r] = [x - f * y for x, y in zip(a[r], a[col])]
    return float(F32(float(det)))


def scalar_matrix(x) -> tuple:
    """``matrix m = x``: x times the identity."""
    return tuple(float(_f(x)) if v else 0.0 for v in IDENTITY)


def translate_matrix(v) -> tuple:
    x, y, z = (float(_f(c)) for c in v)
    return (1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, x, y, z, 1.0)


def scale_matrix(v) -> tuple:
    x, y, z = (float(_f(c)) for c in v)
    return (x, 0.0, 0.0, 0.0, 0.0, y, 0.0, 0.0, 0.0, 0.0, z, 0.0, 0.0, 0.0, 0.0, 1.0)


def rotate_matrix(angle, axis) -> tuple:
    """Rotation by ``angle`` radians about ``axis`` (right-hand rule, row
    vectors), float64 then rounded to binary32 per element: a host value,
    computed once per generation (not a PE value)."""
    import math
    ax = np.asarray([float(a) for a in axis], dtype=np.float64)
    ax = ax / math.sqrt(float(ax @ ax)) if float(ax @ ax) > 0 else np.array([0.0, 0.0, 1.0])
    x, y, z = (float(a) for a in ax)
    c, s = math.cos(float(angle)), math.sin(float(angle))
    t = 1 - c
    rows = ((t * x * x + c, t * x * y + s * z, t * x * z - s * y),
            (t * x * y - s * z, t * y * y + c, t * y * z + s * x),
            (t * x * z + s * y, t * y * z - s * x, t * z * z + c))
    out = []
    for r in range(3):
        out += [float(F32(v)) for v in rows[r]] + [0.0]
    return tuple(out + [0.0, 0.0, 0.0, 1.0])


# ---------------------------------------------------------------- transforms
def space_matrix(ctx, source, target) -> tuple:
    """The matrix taking points from space ``source`` to ``target`` (a space
    name or a matrix): M(source -> current) * M(current -> target)."""
    env = _context(ctx).env
    first = env.matrix(str(source))
    if isinstance(target, str):
        if target in ("current", "camera") and first is IDENTITY:
            return IDENTITY
        second = inverse(env.matrix(target)) if target not in ("current", "camera") else IDENTITY
    else:
        second = tuple(float(x) for x in np.asarray(target, dtype=float).reshape(-1))
    if first == IDENTITY:
        return second
    if second == IDENTITY:
        return first
    return matmul(first, second)


def transform_program(m, how: str) -> tuple:
    """``(terms, translation, divide)`` for transforming a ``how`` (point,
    vector or normal) by matrix ``m``: ``terms[j]`` lists (coefficient, i)
    for input component i (nonzero coefficients only, in i order);
    ``translation[j]`` the constant added last (points; else 0); ``divide``
    the (coefficients, constant) of w when m is projective (points), else None.
    A normal uses the transpose of m's inverse (no translation)."""
    m = [float(x) for x in m]
    if how == "normal":        # n'_j = sum_i n_i (M^-1)^T[i][j] = sum_i n_i (M^-1)[j][i]
        inv = inverse(m)
        terms = tuple(tuple((inv[4 * j + i], i) for i in range(3) if inv[4 * j + i] != 0)
                      for j in range(3))
        return terms, (0.0, 0.0, 0.0), None
    terms = tuple(tuple((m[4 * i + j], i) for i in range(3) if m[4 * i + j] != 0) for j in range(3))
    if how == "vector":
        return terms, (0.0, 0.0, 0.0), None
    translation = (m[12], m[13], m[14])
    divide = None
    if (m[3], m[7], m[11], m[15]) != (0.0, 0.0, 0.0, 1.0):
        divide = (tuple((m[4 * i + 3], i) for i in range(3) if m[4 * i + 3] != 0), m[15])
    return terms, translation, divide


def _combine(terms, constant, p) -> F32:
    acc = None
    for c, i in terms:
        term = p[i] if c == 1.0 else F32(p[i] * _f(c))
        acc = term if acc is None else F32(acc + term)
    if constant != 0.0:
        acc = _f(constant) if acc is None else F32(acc + _f(constant))
    return F32(0.0) if acc is None else acc


def apply_program(program, p) -> tuple:
    """A host point through ``transform_program``'s recipe, in binary32."""
    terms, translation, divide = program
    p = [_f(x) for x in p]
    out = [_combine(terms[j], translation[j], p) for j in range(3)]
    if divide is not None:
        w = _combine(divide[0], divide[1], p)
        out = [F32(x / w) for x in out]
    return tuple(float(x) for x in out)


def transform_value(ctx, how: str, source, target, p):
    """A uniform ``transform`` (module doc), the raw result; ``how``
    "matrix" is ``matrix "space" m`` (m * M(space -> current))."""
    m = space_matrix(ctx, source, target)
    if how == "matrix":
        return matmul([float(x) for x in np.asarray(p, dtype=float).reshape(-1)], m) \
            if m != IDENTITY else p
    if m == IDENTITY:
        return p
    return apply_program(transform_program(m, how), p)


# ---------------------------------------------------------------- emitting (varying work)
# The generated code calls these while it runs: the instructions depend on
# host values (a matrix, a map's channels) known only then.  Scratch: the
# call's scratch bytes (pfman.scratch), binary32 slots at scratch + 4k.

def _emit_program(E, program, src: tuple, dst: tuple, scratch: int) -> None:
    """The PE side of ``apply_program``: the same terms, in the same order."""
    from sim import isa
    f32 = isa.FLOAT32
    terms, translation, divide = program
    tmp = scratch + 12
    accs = [scratch + 4 * j for j in range(3)]

    def combine(terms_j, constant, acc):
        first = True
        for c, i in terms_j:
            if c == 1.0:
                if first:
                    E(isa.Move(acc, src[i], 4))
                else:
                    E(isa.FloatBinary("add", acc, acc, src[i], f32))
            else:
                target = acc if first else tmp
                E(isa.Broadcast(target, f32, float(c)))
                E(isa.FloatBinary("mul", target, src[i], target, f32))
                if not first:
                    E(isa.FloatBinary("add", acc, acc, tmp, f32))
            first = False
        if constant != 0.0:
            if first:
                E(isa.Broadcast(acc, f32, float(constant)))
            else:
                E(isa.Broadcast(tmp, f32, float(constant)))
                E(isa.FloatBinary("add", acc, acc, tmp, f32))
        elif first:
            E(isa.Broadcast(acc, f32, 0.0))

    for j in range(3):
        combine(terms[j], translation[j], accs[j])
    if divide is not None:
        w = scratch + 16
        combine(divide[0], divide[1], w)
        for j in range(3):
            E(isa.FloatBinary("div", accs[j], accs[j], w, f32))
    for j in range(3):
        E(isa.Move(dst[j], accs[j], 4))


def emit_transform(E, ctx, how: str, source, target, src: tuple, dst: tuple, scratch) -> None:
    """A varying transform of the triple at ``src`` into ``dst`` (module doc):
    an identity is a copy (nothing when ``src`` is ``dst``)."""
    from sim import isa
    if how == "matrix":
        raise NotImplementedError("a varying matrix in another space: pfman transforms "
                                  "matrices on the host only")
    m = space_matrix(ctx, source, target)
    if m == IDENTITY:
        for a, b in zip(dst, src):
            if a != b:
                E(isa.Move(a, b, 4))
        return
    if scratch is None:
        raise NotImplementedError("a varying transform needs its scratch bytes")
    _emit_program(E, transform_program(m, how), src, dst, scratch)


def random_seed(ctx) -> int:
    """The seed byte of the next varying random() of this generation."""
    ctx = _context(ctx)
    ctx.seeds = getattr(ctx, "seeds", -1) + 1
    return (ctx.seeds + ctx.env.seed) & 0xFF


def table(values, entries: int, components: int) -> tuple:
    """A uniform array as a TableLookup's entries (numbers exact as floats)."""
    flat = [float(x) for x in np.asarray(values, dtype=object).reshape(-1)]
    return tuple(tuple(flat[k * components:(k + 1) * components]) for k in range(entries))


def map_present(ctx, name) -> bool:
    """Is the map ``name`` in texture memory (True when the frame does not say)?"""
    env = _context(ctx).env
    return not env.textures_known or env.has_texture(str(name))


def map_channels(ctx, name):
    """The map's channel count, or None when the frame does not say."""
    env = _context(ctx).env
    info = env.textureinfo(str(name), "channels")
    return None if info is None else int(info)


def _filled_if_absent(E, ctx, name: str, dst: tuple, fill) -> bool:
    """A map that is not in texture memory: every component is ``fill`` (True)."""
    from sim import isa
    if map_present(ctx, name):
        return False
    for a in dst:
        E(isa.Broadcast(a, isa.FLOAT32, float(fill)))
    return True


def emit_texture(E, ctx, name, dst: tuple, s: int, t: int, channel: int, fill: float,
                 blur: float, scratch) -> None:
    """texture(name[channel], s, t, "blur", b, "fill", f): one TextureLookup
    per channel (channel, channel+1, ...), four taps at (s +- b/2, t +- b/2)
    averaged when b > 0 (in ``scratch``: shifted s, t, the sum, a tap); a
    channel the map lacks, or every channel of a map that is not in texture
    memory, is ``fill`` (sim.isa.Broadcast)."""
    from sim import isa
    f32 = isa.FLOAT32
    name = str(name)
    if _filled_if_absent(E, ctx, name, dst, fill):
        return
    have = map_channels(ctx, name)
    for k, a in enumerate(dst):
        c = channel + k
        if have is not None and c >= have:
            E(isa.Broadcast(a, f32, float(fill)))
            continue
        # a 2-D image (one channel) is read whole; else channel c of (h, w, c)
        ch = -1 if have == 1 or (have is None and len(dst) == 1 and channel == 0) else c
        if blur == 0.0:
            E(isa.TextureLookup(a, s, t, name, f32, f32, channel=ch))
            continue
        ss, tt, acc, tap = (scratch + 4 * i for i in range(4))
        for j, (ds, dt) in enumerate(((-0.5, -0.5), (0.5, -0.5), (-0.5, 0.5), (0.5, 0.5))):
            E(isa.Broadcast(ss, f32, ds * float(blur)))
            E(isa.FloatBinary("add", ss, ss, s, f32))
            E(isa.Broadcast(tt, f32, dt * float(blur)))
            E(isa.FloatBinary("add", tt, tt, t, f32))
            E(isa.TextureLookup(acc if j == 0 else tap, ss, tt, name, f32, f32, channel=ch))
            if j:
                E(isa.FloatBinary("add", acc, acc, tap, f32))
        E(isa.Broadcast(tap, f32, 0.25))
        E(isa.FloatBinary("mul", a, acc, tap, f32))


def emit_map(E, ctx, function: str, name, dst: tuple, point: tuple, channel: int, fill: float,
             samples: int, blur: float, bias: float) -> None:
    """environment() / shadow() lookups (sim.isa EnvironmentLookup,
    ShadowLookup); a map that is not in texture memory gives ``fill`` (0: a
    missing shadow map shadows nothing)."""
    from sim import isa
    name = str(name)
    if _filled_if_absent(E, ctx, name, dst, fill):
        return
    samples = max(1, int(round(float(samples))))
    if function == "shadow":
        E(isa.ShadowLookup(dst[0], point, name, samples, float(blur), float(bias)))
        for a in dst[1:]:
            E(isa.Move(a, dst[0], 4))
        return
    E(isa.EnvironmentLookup(dst[0], point, name, channel, len(dst), samples, float(blur),
                            float(fill)))
