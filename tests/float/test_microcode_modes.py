"""Microcode engine == fast engine for the byte-layout formats (binary32,
bfloat16, and the right-aligned ones: binary16, float<6,17>, tiny formats)
in all six rounding modes, with and without flush-to-zero.

The fast engine is itself checked against numpy float32 and the exact
rational reference (test_float.py); this file pins the microcode programs
(whose cycles feed Table 2) to it on TestFloat-style boundary pairs and
random pairs (uniform bits, close exponents, near underflow / overflow:
``fixedfloat.verify.cases``), and on every pair of operands for the formats of at
most 8 bits.
"""
import numpy as np
import pytest

from fixedfloat import float_fast as F, float_microcode as M
from fixedfloat.cycles import count_cycles
from fixedfloat.float_format import BFLOAT16, FLOAT16, FLOAT32, FloatFormat
from fixedfloat.verify.cases import boundary, random_bits   # TestFloat-style patterns

U64 = np.uint64
MODES = ["half_even", "down", "up", "zero", "half_away", "half_up"]
BINARY = ["add", "sub", "mul", "div"]


def operands(fmt, seed):
    rng = np.random.default_rng(seed)
    c = boundary(fmt)
    pairs = rng.integers(0, len(c), (2, 12000))
    a = np.concatenate([c[pairs[0]], c, random_bits(rng, fmt, 12000)])
    b = np.concatenate([c[pairs[1]], c[::-1], random_bits(rng, fmt, 12000)])
    return a, b


# p % 8 != 0, p <= 24: the right-aligned byte-layout programs
RIGHT = [FLOAT16, FloatFormat(6, 17)]
# every pair of operands (width <= 8): p = 4, 3, 5, 4; (3, 4) and (2, 3) have
# bias < p (subnormal square roots), (2, 3) is 6 bits wide
TINY = [FloatFormat(4, 3), FloatFormat(5, 2), FloatFormat(3, 4), FloatFormat(2, 3)]


def _check(fmt, a, b, mode, ftz):
    for op in BINARY:
        got = getattr(M, op)(a, b, fmt, mode, ftz)
        want = getattr(F, op)(a, b, fmt, mode, ftz)
        bad = np.flatnonzero(got != want)
        assert bad.size == 0, [(op, hex(a[i]), hex(b[i]), hex(got[i]), hex(want[i])) for i in bad[:4]]
    got, want = M.sqrt(a, fmt, mode, ftz), F.sqrt(a, fmt, mode, ftz)
    bad = np.flatnonzero(got != want)
    assert bad.size == 0, [("sqrt", hex(a[i]), hex(got[i]), hex(want[i])) for i in bad[:4]]


@pytest.mark.parametrize("fmt", [FLOAT32, BFLOAT16] + RIGHT, ids=lambda f: f.name)
@pytest.mark.parametrize("ftz", [False, True], ids=["ieee", "ftz"])
@pytest.mark.parametrize("mode", MODES)
def test_microcode_equals_fast(fmt, mode, ftz):
    a, b = operands(fmt, 100 + MODES.index(mode) + 10 * ftz + 20 * fmt.width
                    + (fmt is FLOAT16))
    _check(fmt, a, b, mode, ftz)


def test_boundary_set_covers_the_cases():
    """The boundary set really holds subnormals, infinities, NaNs and both signs
    (so the test above cannot pass vacuously on normal numbers only)."""
    for fmt in [FLOAT32, BFLOAT16] + RIGHT:
        c = boundary(fmt)
        mag = c & U64(fmt.sign_bit - 1)
        e = mag >> U64(fmt.man_bits)
        assert np.any((e == 0) & (mag != 0)) and np.any(mag == U64(fmt.inf_bits))
        assert np.any(mag > U64(fmt.inf_bits)) and np.any(c >= U64(fmt.sign_bit))


@pytest.mark.parametrize("fmt", TINY, ids=lambda f: f.name)
def test_microcode_equals_fast_all_pairs(fmt):
    """Every pair of encodings of a format of at most 8 bits, every op, mode
    and ftz setting."""
    n = 1 << fmt.width
    a = np.repeat(np.arange(n, dtype=U64), n)
    b = np.tile(np.arange(n, dtype=U64), n)
    for mode in MODES:
        for ftz in (False, True):
            _check(fmt, a, b, mode, ftz)


@pytest.mark.parametrize("fmt", [FloatFormat(4, 7), FloatFormat(5, 15), FloatFormat(3, 20),
                                 FloatFormat(7, 8), FloatFormat(9, 7), FloatFormat(11, 15),
                                 FloatFormat(5, 30)],
                         ids=lambda f: f.name)
def test_microcode_equals_fast_more_formats(fmt):
    """Byte-aligned formats with small biases (subnormal square roots) or wide
    exponents (mul/div on the generic programs), right-aligned ones with
    p % 8 == 1 and a small exponent, a generic one with bias < p: boundary
    pairs and uniform bits."""
    rng = np.random.default_rng(fmt.width + 100 * fmt.exp_bits)
    c = boundary(fmt)
    n = 3000
    a = np.concatenate([c[rng.integers(0, len(c), n)], rng.integers(0, 1 << fmt.width, n, dtype=U64)])
    b = np.concatenate([c[rng.integers(0, len(c), n)], rng.integers(0, 1 << fmt.width, n, dtype=U64)])
    for mode in MODES:
        for ftz in (False, True):
            _check(fmt, a, b, mode, ftz)


@pytest.mark.parametrize("fmt", [FLOAT32, BFLOAT16] + RIGHT + TINY, ids=lambda f: f.name)
def test_cycles_data_independent(fmt):
    """Each program's cycles do not depend on the operands (ones, zeros,
    specials, subnormals, random bits: the same count)."""
    rng = np.random.default_rng(7)
    c = boundary(fmt)
    one = np.full(len(c), fmt.bias << fmt.man_bits, dtype=U64)
    data = [(one, one), (c, c[::-1]), (c[rng.permutation(len(c))], c),
            (one[:1], c[:1])]
    for mode in ("half_even", "down", "half_up"):
        for ftz in (False, True):
            for op in BINARY + ["sqrt"]:
                counts = set()
                for a, b in data:
                    with count_cycles() as cc:
                        if op == "sqrt":
                            M.sqrt(a, fmt, mode, ftz)
                        else:
                            getattr(M, op)(a, b, fmt, mode, ftz)
                    counts.add(cc.cycles)
                assert len(counts) == 1, (op, mode, ftz, counts)


def test_right_aligned_cycles_within_the_byte_aligned_ones():
    """A right-aligned format costs at most the byte-aligned format with the
    next multiple-of-8 precision and the same exponent width, or 8 exponent
    bits (IEEE and ftz, every op; nearest-even)."""
    def cyc(fmt, op, ftz):
        x = np.array([fmt.bias << fmt.man_bits], dtype=U64)
        with count_cycles() as cc:
            if op == "sqrt":
                M.sqrt(x, fmt, "half_even", ftz)
            else:
                getattr(M, op)(x, x, fmt, "half_even", ftz)
        return cc.cycles
    pairs = [(f, FloatFormat(f.exp_bits, -(-f.precision // 8) * 8 - 1)) for f in RIGHT + TINY]
    # and with the exponent of binary32: binary16 vs float<8,15>, float<4,3> vs bfloat16
    pairs += [(FLOAT16, FloatFormat(8, 15)), (FloatFormat(4, 3), BFLOAT16)]
    for fmt, ref in pairs:
        for op in BINARY + ["sqrt"]:
            for ftz in (False, True):
                assert cyc(fmt, op, ftz) <= cyc(ref, op, ftz), (fmt, ref, op, ftz)


# The long version (every binary16/bfloat16 value against many partners, 3e5 random binary32
# pairs, every mode and ftz setting) is a campaign of `make exhaustive`:
# python -m fixedfloat.verify ops --format binary32,bfloat16,binary16 --modes all --ftz both \
#     --cases 524288 --against microcode
