"""Fixed and Float as numpy-like arrays: shape operations, indexing, iteration and
item assignment act on the stored words exactly as numpy acts on an array of them
(the reference here is numpy itself on ``.raw`` / ``.bits``), charge no PE cycles,
and mixing formats raises TypeError naming both."""

from fractions import Fraction

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat import FLOAT16, FLOAT32, Fixed, FixedFormat, Float

SHAPE = (2, 3, 4)
F16_8 = FixedFormat(16, 8)


def make_fixed(seed=0):
    raw = np.random.default_rng(seed).integers(-2 ** 15, 2 ** 15, SHAPE)
    return Fixed.from_raw(raw, F16_8)


def make_float32(seed=0):
    return Float.from_bits(np.random.default_rng(seed).integers(0, 2 ** 32, SHAPE,
                                                                 dtype=np.uint64), FLOAT32)


def make_float16(seed=0):
    return Float.from_bits(np.random.default_rng(seed).integers(0, 2 ** 16, SHAPE), FLOAT16)


MAKERS = [make_fixed, make_float32, make_float16]


def store(x):
    return x.raw if isinstance(x, Fixed) else x.bits


@pytest.fixture(params=MAKERS, ids=lambda m: m.__name__[5:])
def make(request):
    return request.param


def same(got, want_store, like):
    assert type(got) is type(like) and got.fmt == like.fmt
    assert got.shape == want_store.shape and np.array_equal(store(got), want_store)


SHAPE_OPS = [
    ("reshape", lambda x: x.reshape(6, 4), lambda s: s.reshape(6, 4)),
    ("reshape-tuple", lambda x: x.reshape((4, -1)), lambda s: s.reshape((4, -1))),
    ("np.reshape", lambda x: np.reshape(x, (24,)), lambda s: s.reshape(24)),
    ("T", lambda x: x.T, lambda s: s.T),
    ("transpose", lambda x: x.transpose(1, 0, 2), lambda s: s.transpose(1, 0, 2)),
    ("np.transpose", lambda x: np.transpose(x, (2, 0, 1)), lambda s: s.transpose(2, 0, 1)),
    ("ravel", lambda x: x.ravel(), lambda s: s.ravel()),
    ("np.ravel", lambda x: np.ravel(x), lambda s: s.ravel()),
    ("flatten", lambda x: x.flatten(), lambda s: s.flatten()),
    ("squeeze", lambda x: x[:, :1].squeeze(), lambda s: s[:, :1].squeeze()),
    ("np.squeeze", lambda x: np.squeeze(x[:1], axis=0), lambda s: s[:1].squeeze(0)),
    ("broadcast_to", lambda x: x[0].broadcast_to((5, 3, 4)),
     lambda s: np.broadcast_to(s[0], (5, 3, 4))),
    ("ff.broadcast_to", lambda x: ff.broadcast_to(x[:, :1], (2, 7, 4)),
     lambda s: np.broadcast_to(s[:, :1], (2, 7, 4))),
    ("np.broadcast_to", lambda x: np.broadcast_to(x, (3, 2, 3, 4)),
     lambda s: np.broadcast_to(s, (3, 2, 3, 4))),
    ("ff.concatenate", lambda x: ff.concatenate([x, x[:1]], axis=0),
     lambda s: np.concatenate([s, s[:1]])),
    ("np.concatenate", lambda x: np.concatenate([x, x], axis=2),
     lambda s: np.concatenate([s, s], axis=2)),
    ("ff.stack", lambda x: ff.stack([x, x, x], axis=1), lambda s: np.stack([s, s, s], axis=1)),
    ("np.stack", lambda x: np.stack([x[0], x[1]]), lambda s: np.stack([s[0], s[1]])),
    ("copy", lambda x: x.copy(), lambda s: s.copy()),
    ("np.copy", lambda x: np.copy(x), lambda s: s.copy()),
    ("int", lambda x: x[1], lambda s: s[1]),
    ("ints", lambda x: x[1, 2, 3], lambda s: np.asarray(s[1, 2, 3])),
    ("slices", lambda x: x[:, 1:, ::2], lambda s: s[:, 1:, ::2]),
    ("ellipsis", lambda x: x[..., -1], lambda s: s[..., -1]),
    ("bool mask", lambda x: x[store(x) % 3 == 0], lambda s: s[s % 3 == 0]),
    ("row mask", lambda x: x[np.array([False, True])], lambda s: s[np.array([False, True])]),
    ("int array", lambda x: x[np.array([1, 0, 1])], lambda s: s[np.array([1, 0, 1])]),
    ("mixed", lambda x: x[0, [2, 0], 1:3], lambda s: s[0, [2, 0], 1:3]),
]


@pytest.mark.parametrize("name,op,ref", SHAPE_OPS, ids=[o[0] for o in SHAPE_OPS])
def test_shape_operations_are_numpys_on_the_stored_words_and_free(make, name, op, ref):
    x = make()
    with ff.count_cycles() as c:
        got = op(x)
    assert c.cycles == 0 and not c.by_op
    same(got, ref(store(x)), x)


def test_views_share_memory_like_numpys(make):
    x = make()
    for view in (x.T, x.reshape(24), x[1:], x.ravel(), x.transpose(2, 1, 0)):
        assert np.shares_memory(store(view), store(x))
    for fresh in (x.flatten(), x.copy(), x[np.array([0, 1])], +x):
        assert not np.shares_memory(store(fresh), store(x))
    v = x.T
    v[0, 0, 0] = x[1, 2, 3]                                   # writes through to x
    assert store(x)[0, 0, 0] == store(x)[1, 2, 3]
    with pytest.raises(ValueError, match="read-only"):
        x[0].broadcast_to((2, 3, 4))[0] = x[1]                # numpy's read-only broadcast


def test_len_shape_ndim_size_iteration(make):
    x = make()
    assert (len(x), x.shape, x.ndim, x.size) == (2, SHAPE, 3, 24)
    assert (np.shape(x), np.ndim(x), np.size(x), np.size(x, 1)) == (SHAPE, 3, 24, 3)
    rows = list(x)
    assert len(rows) == 2 and all(type(r) is type(x) and r.fmt == x.fmt for r in rows)
    assert np.array_equal(np.stack([store(r) for r in rows]), store(x))
    scalar = x[0, 0, 0]
    assert scalar.shape == () and scalar.ndim == 0
    with pytest.raises(TypeError, match="0-d"):
        len(scalar)
    with pytest.raises(TypeError, match="0-d"):
        iter(scalar)


def test_item_assignment_is_a_free_host_store(make):
    x, y = make(1), make(2)
    want = store(x).copy()
    mask = store(y) % 2 == 1
    want[mask] = store(y)[mask]
    want[0, 1] = store(y)[1, 2]
    with ff.count_cycles() as c:
        x[mask] = y[mask]
        x[0, 1] = y[1, 2]
    assert c.cycles == 0 and not c.by_op
    assert np.array_equal(store(x), want)


def test_assigning_numbers_converts_as_from_float():
    x = make_fixed()
    x[0, 0] = [1.3, -2.71875, 0.005, 200.0]      # rounding "down", wrapping: from_float's default
    want = [int(np.floor(Fraction(v) * 256)) for v in (1.3, -2.71875, 0.005)]
    want.append(((200 * 256 + 2 ** 15) % 2 ** 16) - 2 ** 15)
    assert x.raw[0, 0].tolist() == want
    x[1] = 3
    assert (x.raw[1] == 3 * 256).all()
    y = make_float32()
    y[y > 0] = 0.1
    assert (y.bits[y.to_numpy() > 0] == np.float32(0.1).view(np.uint32)).all()
    h = make_float16()
    h[0, 0, :3] = np.array([1e-7, 65519.0, 70000.0])   # nearest-even, overflow to inf
    with np.errstate(over="ignore"):
        want16 = np.array([1e-7, 65519.0, 70000.0]).astype(np.float16).view(np.uint16)
    assert np.array_equal(h.bits[0, 0, :3], want16)
    with ff.rounding("zero"):                        # Float.from_float takes the current mode
        h[1, 1, 1] = 70000.0
    assert int(h.bits[1, 1, 1]) == 0x7BFF            # largest finite binary16


@pytest.mark.parametrize("a,b,message", [
    (make_fixed, lambda: Fixed.from_raw(np.zeros(4, int), FixedFormat(8, 0)),
     r"formats differ \(fixed<16,8> vs fixed<8,0>\).*\.cast\(FixedFormat\(16, 8\)\)"),
    (make_float32, lambda: Float.from_float(np.zeros(4), FLOAT16),
     r"formats differ \(binary32 vs binary16\).*\.to_format\(FloatFormat\(8, 23\)\)"),
    (make_fixed, lambda: Float.from_float(np.zeros(4)), "cannot mix Fixed .* with Float"),
    (make_float16, lambda: Fixed.from_raw(np.zeros(4, int), F16_8), "cannot mix Float .* Fixed"),
])
def test_assigning_another_format_raises_naming_both(a, b, message):
    x, before = a(), store(a()).copy()
    with pytest.raises(TypeError, match=message):
        x[0, 0] = b()
    assert np.array_equal(store(x), before)
    with pytest.raises(TypeError, match=message):
        ff.concatenate([x[0], b()[None, :].broadcast_to((3, 4))])


def test_index_with_a_fixed_is_refused():
    x = make_fixed()
    with pytest.raises(TypeError, match="bool mask"):
        x[Fixed.from_raw([0, 1], FixedFormat(8, 0))]
