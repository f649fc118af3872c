"""Raw integers <-> byte planes (the PE memory layout of a multi-byte number).

A number of ``nbytes`` bytes is a list of ``nbytes`` contiguous uint8 arrays,
least significant first, one element per lane.  Loading a value into pixel
memory and reading it back is what the host does between operations; it
costs no PE cycles here (the cost of operations starts with their operands in
pixel memory, as in Table 2).

Both directions are exact for every integer dtype and for object arrays of
Python ints; the native paths below only avoid strided copies (a uint8
column of an int64 array is slow to copy out).
"""

from __future__ import annotations

import numpy as np

U8 = np.uint8


def _word_dtype(nbytes: int, signed: bool):
    """The narrowest numpy integer type holding ``nbytes`` bytes."""
    bits = 16 if nbytes <= 2 else 32 if nbytes <= 4 else 64
    return np.dtype(f"{'i' if signed else 'u'}{bits // 8}")


_UWORD = {n: _word_dtype(n, False) for n in range(1, 9)}
_SWORD = {n: _word_dtype(n, True) for n in range(1, 9)}
_SHIFTS = {n: tuple(8 * i for i in range(1, n)) for n in range(1, 9)}
#: little-endian unsigned words of 2, 4, 8 bytes (their uint8 views are the planes, low first)
_LE = {2: np.dtype("<u2"), 4: np.dtype("<u4"), 8: np.dtype("<u8")}


class Packed(list):
    """Byte planes that are the low bytes of one lane-major little-endian unsigned array
    ``word`` (each plane a column view of it): the fused chains of ``fixedfloat.words`` and
    ``from_planes`` read ``word`` instead of the planes (one numpy pass for a whole chain).
    Prefix slices stay packed; any other list operation gives a plain list of planes, and
    one that changes the list in place drops ``word`` (None: read the planes)."""

    __slots__ = ("word",)

    def _unpacking(name):
        def method(self, *args):
            self.word = None                    # the planes no longer are the word's bytes
            return getattr(list, name)(self, *args)
        method.__name__ = name
        return method

    for _name in ("__setitem__", "__delitem__", "__iadd__", "__imul__", "append", "extend",
                  "insert", "pop", "remove", "reverse", "sort", "clear"):
        locals()[_name] = _unpacking(_name)
    del _name, _unpacking

    def __getitem__(self, i):
        if isinstance(i, slice) and i.start in (None, 0) and i.step in (None, 1):
            n = len(range(*i.indices(len(self))))
            if n == len(self):
                return self
            p = Packed(list.__getitem__(self, i))
            p.word = self.word
            return p
        return list.__getitem__(self, i)


def packed(word: np.ndarray, nbytes: int) -> "Packed | list":
    """The ``nbytes`` (<= the word's size) low byte planes of the little-endian unsigned
    array ``word``, as column views."""
    u8 = word.view(U8).reshape(-1, word.dtype.itemsize)
    p = Packed(u8[:, i] for i in range(nbytes))
    p.word = word
    return p


def word_of(planes, nbytes: int):
    """The unsigned integer value of the planes as uint64 (None unless ``planes`` is
    ``Packed`` with exactly ``nbytes`` planes); exact below 2**64."""
    if not isinstance(planes, Packed) or len(planes) != nbytes or planes.word is None:
        return None
    w = planes.word
    v = w.astype(np.uint64)
    if nbytes < w.dtype.itemsize:
        v &= np.uint64((1 << (8 * nbytes)) - 1)
    return v


def to_planes(raw: np.ndarray, nbytes: int) -> list[np.ndarray]:
    """Two's-complement bytes of ``raw`` (any integer dtype, or object)."""
    flat = (raw if type(raw) is np.ndarray else np.asarray(raw)).reshape(-1)
    kind = flat.dtype.kind
    if kind == "i" or kind == "u":                   # the hot path: no checks needed
        if nbytes == 1:
            return [flat.astype(U8)]                 # a C integer cast keeps the low bits
        if nbytes <= 8:                              # one cast; the planes are its bytes
            return packed(flat.astype(_LE[_UWORD[nbytes].itemsize]), nbytes)
    if flat.dtype == object:
        return [np.array([(int(v) >> (8 * i)) & 0xFF for v in flat], dtype=U8)
                for i in range(nbytes)]
    if flat.dtype.kind not in "iub":
        raise ValueError(f"byte planes need integers, got dtype {flat.dtype}")
    if nbytes == 1:
        return [flat.astype(U8)]                     # a C integer cast keeps the low bits
    w = flat.astype(_word_dtype(min(nbytes, 8), False))
    planes = [w.astype(U8)] + [(w >> (8 * i)).astype(U8) for i in range(1, min(nbytes, 8))]
    if nbytes > 8:
        ext = (np.where(flat < 0, 0xFF, 0) if flat.dtype.kind == "i"
               else np.zeros(len(flat), np.int64)).astype(U8)
        planes += [ext.copy() for _ in range(nbytes - 8)]
    return planes


def from_planes(planes: list[np.ndarray], signed: bool) -> np.ndarray:
    """Integers from byte planes: int64 if they fit, else uint64 (unsigned 64
    bits) or object (wider)."""
    n = len(planes)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    w = planes.word if isinstance(planes, Packed) else None
    if w is not None and n == w.dtype.itemsize and n < 8:
        # the word itself, read signed or not
        return (w.view(w.dtype.str.replace("u", "i")) if signed else w).astype(np.int64)
    if w is not None and n < 8:
        v = word_of(planes, n).view(np.int64)
        if signed:
            sh = np.int64(64 - 8 * n)
            v <<= sh
            v >>= sh
        return v
    if w is not None and n == 8:
        v = w.astype(np.uint64, copy=False)
        return v.view(np.int64) if signed else v
    if n <= 8:
        dt = _SWORD[n] if signed else _UWORD[n]
        top = planes[-1]
        acc = (top.view(np.int8) if signed else top).astype(dt)   # sign- or zero-extended
        for p in reversed(planes[:-1]):
            acc <<= 8
            acc |= p
        if n == 8 and not signed:
            return acc
        return acc.astype(np.int64, copy=False)
    lanes = planes[0].shape[0]
    out = np.zeros(lanes, dtype=object)
    for i, p in enumerate(planes):
        out = out + (p.astype(object) << (8 * i))
    if signed:
        bits = 8 * n
        out = np.array([v - (1 << bits) if v >= (1 << (bits - 1)) else v for v in out], dtype=object)
    return out


# -- float encodings: 1-D uint64 arrays <-> byte planes ---------------------------
# (the float microcode's operands and results; read through a little-endian
# uint64 view and transposed in one copy, so no per-byte shifting)
_LE64 = np.dtype("<u8")


def encoding_planes(bits: np.ndarray, nbytes: int) -> list[np.ndarray]:
    """The ``nbytes`` low bytes of each uint64 encoding, least significant first."""
    u = np.ascontiguousarray(bits, dtype=_LE64)
    return list(u.view(U8).reshape(-1, 8)[:, :nbytes].T.copy())


def from_encoding_planes(planes: list[np.ndarray]) -> np.ndarray:
    """The uint64 encodings whose bytes are ``planes`` (at most 8)."""
    n, nb = len(planes[0]), len(planes)
    w = 4 if nb <= 4 else 8
    out = np.zeros((n, w), U8) if nb < w else np.empty((n, w), U8)
    for i, p in enumerate(planes):
        out[:, i] = p
    return out.view("<u%d" % w).reshape(n).astype(np.uint64)
