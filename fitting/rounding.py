"""Rounding fitted coefficients to binary32, one at a time, refitting the rest.

Order: c[0], c[1], ..., c[n-1] (low degree first: those matter most, and the higher
ones that are still free can absorb the rounding error).  For each coefficient both
binary32 neighbours of the current float64 value are tried (round down / round up);
with each, the still-free coefficients are refitted by the minimax LP (minimax.py,
monomial basis, QR-preconditioned), and the neighbour giving the smaller refitted
float64 relative error is kept.  The last coefficient is chosen the same way by the
float64 relative error with nothing left to refit.

``polish`` is an optional last step that works on the *binary32-evaluated* error
(the only error that matters): coordinate search over +-1 ulp changes of each
coefficient, accepted while the sampled max ulp error decreases.
"""
from fractions import Fraction

import numpy as np

F32 = np.float32


def round32(q: Fraction) -> np.float32:
    """The binary32 value nearest to the rational q (ties to even), normal range only."""
    q = Fraction(q)
    if q == 0:
        return F32(0.0)
    sign, m = (-1 if q < 0 else 1), abs(q)
    e = m.numerator.bit_length() - m.denominator.bit_length()   # 2^(e-1) <= m < 2^(e+1)
    if Fraction(2) ** e > m:
        e -= 1                                                  # now 2^e <= m < 2^(e+1)
    if not -126 <= e <= 127:
        raise ValueError(f"round32: {float(q)!r} is outside binary32's normal range")
    scaled = m * Fraction(2) ** (23 - e)                        # in [2^23, 2^24)
    k, rem = divmod(scaled.numerator, scaled.denominator)
    twice = 2 * rem
    if twice > scaled.denominator or (twice == scaled.denominator and k % 2 == 1):
        k += 1
    return F32(sign * k * 2.0 ** (e - 23))


def neighbours32(v):
    """The binary32 values just below/above (or equal to) float64 v, nearest first."""
    r = F32(v)
    other = np.nextafter(r, F32(np.inf) if float(r) < v else F32(-np.inf))
    if float(r) == v:
        return [r]
    return [r, other]


def round_coefficients(problem, coef):
    """Return binary32 coefficients (np.float32 array) by round-one-then-refit."""
    n = len(coef)
    fixed = {}
    current = np.array(coef, dtype=np.float64)
    for j in range(n):
        best = None
        for cand in neighbours32(current[j]):
            trial = dict(fixed)
            trial[j] = float(cand)
            if len(trial) < n:
                c, err = problem.solve(fixed=trial)
            else:
                c = np.array([trial[i] for i in range(n)])
                err = float(np.max(np.abs(problem.relative_error(c, problem.fine))))
            if best is None or err < best[0]:
                best = (err, cand, c)
        fixed[j] = float(best[1])
        current = best[2]
    return np.array([fixed[j] for j in range(n)], dtype=F32), best[0]


def polish(coef32, score, passes=3):
    """Coordinate search of +-1 ulp steps on coef32 minimising score(coef32) (a float)."""
    c = np.array(coef32, dtype=F32)
    best = score(c)
    for _ in range(passes):
        improved = False
        for j in range(len(c)):
            for direction in (-np.inf, np.inf):
                trial = c.copy()
                trial[j] = np.nextafter(c[j], F32(direction))
                s = score(trial)
                if s < best:
                    c, best, improved = trial, s, True
        if not improved:
            break
    return c, best
