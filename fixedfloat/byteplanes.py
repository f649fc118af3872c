"""Raw integers <-> byte planes (the PE memory layout of a multi-byte number).

A number of ``nbytes`` bytes is a list of ``nbytes`` uint8 arrays, least
significant first, one element per lane.  Loading a value into pixel memory
and reading it back is what the host does between operations; it costs no
PE cycles here (the cost of operations starts with their operands in pixel
memory, as in Table 2).
"""

from __future__ import annotations

import numpy as np


def to_planes(raw: np.ndarray, nbytes: int) -> list[np.ndarray]:
    """Two's-complement bytes of ``raw`` (any integer dtype, or object)."""
    flat = np.asarray(raw).reshape(-1)
    if flat.dtype == object:
        return [np.array([(int(v) >> (8 * i)) & 0xFF for v in flat], dtype=np.uint8)
                for i in range(nbytes)]
    as64 = np.ascontiguousarray(flat.astype(np.uint64 if flat.dtype == np.uint64 else np.int64,
                                            copy=False))
    b = as64.view(np.uint8).reshape(-1, 8)           # little-endian bytes of each lane
    planes = [b[:, i].copy() for i in range(min(nbytes, 8))]
    if nbytes > 8:
        ext = np.where(as64.view(np.int64) < 0, 0xFF, 0).astype(np.uint8) \
            if flat.dtype != np.uint64 else np.zeros(len(flat), np.uint8)
        planes += [ext.copy() for _ in range(nbytes - 8)]
    return planes


def from_planes(planes: list[np.ndarray], signed: bool) -> np.ndarray:
    """Integers from byte planes: int64 if they fit, else uint64 (unsigned 64
    bits) or object (wider)."""
    n = len(planes)
    lanes = planes[0].shape[0] if n else 0
    if n in (1, 2, 4, 8) and not (n == 8 and not signed):
        packed = np.empty((lanes, n), dtype=np.uint8)
        for i, p in enumerate(planes):
            packed[:, i] = p
        native = np.dtype(f"<{'i' if signed else 'u'}{n}")
        return packed.view(native).reshape(-1).astype(np.int64)
    if n <= 8:
        acc = np.zeros(lanes, dtype=np.uint64)
        for i, p in enumerate(planes):
            acc |= p.astype(np.uint64) << np.uint64(8 * i)
        if n == 8 and not signed:
            return acc
        v = acc.view(np.int64)
        if signed and 0 < n < 8:
            sh = np.int64(64 - 8 * n)
            v = (v << sh) >> sh                      # sign-extend from bit 8n-1
        return v
    out = np.zeros(lanes, dtype=object)
    for i, p in enumerate(planes):
        out = out + (p.astype(object) << (8 * i))
    if signed:
        bits = 8 * n
        out = np.array([v - (1 << bits) if v >= (1 << (bits - 1)) else v for v in out], dtype=object)
    return out
