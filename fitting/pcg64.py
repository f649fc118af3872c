"""``numpy.random.default_rng(seed).integers(a, b, n, dtype=np.uint64)``, written out.

The fitting samples (measure.sample) are drawn from this stream; numpy does not promise that
a Generator's stream stays the same across its versions, so the algorithm is fixed here and a
test checks it against the installed numpy.  It is numpy's documented construction:

* SeedSequence(seed) (O'Neill's seed_seq hash, pool of four 32-bit words) -> generate_state(4)
  as four 64-bit words w0..w3 (pairs of 32-bit words, low word first);
* PCG64 (128-bit LCG, multiplier 0x2360ED051FC65DA44385DF649FCCF645, XSL-RR output) seeded
  with state s = w0 2^64 + w1 and increment inc = 2 (w2 2^64 + w3) + 1:
  state = 0; step; state += s; step  (step: state = state * MULT + inc mod 2^128);
  next64: step, then rotr64(hi ^ lo, state >> 122); next32: the low half of a next64, the
  high half kept for the following call;
* integers with a range r = b - 1 - a < 2^32: Lemire's nearly divisionless method on
  next32, m = x (r + 1); reject while (m mod 2^32) < (2^32 - (r + 1)) mod (r + 1).
"""
from __future__ import annotations

import numpy as np

_M32 = 0xFFFFFFFF
_M64 = (1 << 64) - 1
_M128 = (1 << 128) - 1
_MULT = 0x2360ED051FC65DA44385DF649FCCF645
_INIT_A, _MULT_A = 0x43B0D7E5, 0x931E8875
_INIT_B, _MULT_B = 0x8B51F9DD, 0x58F38DED
_MIX_L, _MIX_R = 0xCA01F9DD, 0x4973F715
_POOL = 4


def _seed_words(seed: int) -> list:
    words = []
    while True:
        words.append(seed & _M32)
        seed >>= 32
        if seed == 0:
            return words


def _seed_state(seed: int, n_words64: int) -> list:
    """SeedSequence(seed).generate_state(n_words64, np.uint64) as Python ints."""
    hash_a = [_INIT_A]

    def hashmix(value):
        value ^= hash_a[0]
        hash_a[0] = (hash_a[0] * _MULT_A) & _M32
        value = (value * hash_a[0]) & _M32
        return value ^ (value >> 16)

    def mix(x, y):
        r = (_MIX_L * x - _MIX_R * y) & _M32
        return r ^ (r >> 16)

    entropy = _seed_words(seed)
    pool = [hashmix(entropy[i] if i < len(entropy) else 0) for i in range(_POOL)]
    for src in range(_POOL):
        for dst in range(_POOL):
            if src != dst:
                pool[dst] = mix(pool[dst], hashmix(pool[src]))
    for src in range(_POOL, len(entropy)):
        for dst in range(_POOL):
            pool[dst] = mix(pool[dst], hashmix(entropy[src]))
    hash_b = _INIT_B
    words32 = []
    for i in range(2 * n_words64):
        v = pool[i % _POOL] ^ hash_b
        hash_b = (hash_b * _MULT_B) & _M32
        v = (v * hash_b) & _M32
        words32.append(v ^ (v >> 16))
    return [words32[2 * i] | (words32[2 * i + 1] << 32) for i in range(n_words64)]


class PCG64Stream:
    """The PCG64 bit generator of ``np.random.default_rng(seed)``."""

    def __init__(self, seed: int):
        w = _seed_state(seed, 4)
        init_state = (w[0] << 64) | w[1]
        self.inc = (((w[2] << 64) | w[3]) << 1 | 1) & _M128
        self.state = 0
        self._step()
        self.state = (self.state + init_state) & _M128
        self._step()
        self._half = None

    def _step(self):
        self.state = (self.state * _MULT + self.inc) & _M128

    def next64(self) -> int:
        self._step()
        s = self.state
        x = ((s >> 64) ^ s) & _M64
        rot = s >> 122
        return ((x >> rot) | (x << (64 - rot))) & _M64

    def next32(self) -> int:
        if self._half is not None:
            h, self._half = self._half, None
            return h
        v = self.next64()
        self._half = v >> 32
        return v & _M32

    def integers(self, a: int, b: int, n: int) -> np.ndarray:
        """n draws uniform on [a, b) as uint64 (numpy's bounded method for b - a <= 2^32)."""
        r = b - 1 - a
        if not 0 <= r <= _M32:
            raise ValueError(f"integers: range [{a}, {b}) must hold 1 to 2^32 values")
        out = np.empty(n, dtype=np.uint64)
        if r == 0:
            out[:] = a
            return out
        if r == _M32:
            for i in range(n):
                out[i] = a + self.next32()
            return out
        excl = r + 1
        threshold = (_M32 - r) % excl
        # next32 inlined (the hot loop): one next64 serves two draws, low half first
        state, inc, half = self.state, self.inc, self._half
        vals = []
        for _ in range(n):
            while True:
                if half is not None:
                    x, half = half, None
                else:
                    state = (state * _MULT + inc) & _M128
                    w = ((state >> 64) ^ state) & _M64
                    rot = state >> 122
                    w = ((w >> rot) | (w << (64 - rot))) & _M64
                    x, half = w & _M32, w >> 32
                m = x * excl
                low = m & _M32
                if low >= excl or low >= threshold:
                    break
            vals.append(m >> 32)
        self.state, self._half = state, half
        out[:] = vals
        out += np.uint64(a)
        return out
