"""Small dense linear algebra whose bits do not depend on the machine.

numpy's ``@``, ``np.dot``, ``np.linalg.qr/solve/lstsq`` call BLAS / LAPACK, whose last bits
depend on the OpenBLAS kernel picked for the CPU and on the thread count; ``np.sum`` and
``np.linspace`` may change between numpy versions.  The fits here need only tall-thin
matrices (m ~ 1000-3000 rows, k <= 16 columns), so everything is written with elementwise
float64 operations in a fixed order plus ``math.fsum`` (the correctly rounded sum of its
arguments, unique whatever the machine):

* ``matvec(A, x)``: column by column, ``acc = A[:,0] x0; acc = acc + A[:,j] xj`` in order;
* ``dot(a, b)``: ``fsum(a * b)`` (each product rounded, then one correctly rounded sum);
* ``qr(A)``: modified Gram-Schmidt applied twice per column ("twice is enough"), so Q has
  orthonormal columns to float64 accuracy, R upper triangular with a positive diagonal;
* ``solve_upper(R, y)``: back substitution with fsum;
* ``linspace(a, b, n)``: a + k (b - a) / (n - 1) for k = 0 .. n-1 with the ends exact.
"""
from __future__ import annotations

from math import fsum, sqrt

import numpy as np

F64 = np.float64


def dot(a, b) -> float:
    """sum a_i b_i: the products rounded, then summed exactly and rounded once."""
    return fsum((np.asarray(a, dtype=F64) * np.asarray(b, dtype=F64)).tolist())


def matvec(A, x) -> np.ndarray:
    """A @ x for a tall A (m x k), accumulated column by column in order."""
    A = np.asarray(A, dtype=F64)
    acc = A[:, 0] * float(x[0])
    for j in range(1, A.shape[1]):
        acc = acc + A[:, j] * float(x[j])
    return acc


def rmatvec(A, y) -> np.ndarray:
    """A.T @ y: one ``dot`` per column."""
    A = np.asarray(A, dtype=F64)
    return np.array([dot(A[:, j], y) for j in range(A.shape[1])], dtype=F64)


def qr(A) -> tuple[np.ndarray, np.ndarray]:
    """Thin QR of a full-rank tall A: (Q m x k with orthonormal columns, R k x k upper
    triangular, diagonal > 0), by modified Gram-Schmidt with one reorthogonalisation.
    LinAlgError when a column keeps less than 1e-12 of its length after the projection."""
    A = np.asarray(A, dtype=F64)
    m, k = A.shape
    Q = np.empty((m, k), dtype=F64)
    R = np.zeros((k, k), dtype=F64)
    for j in range(k):
        v = A[:, j].copy()
        size = sqrt(dot(v, v))
        for _ in range(2):
            for i in range(j):
                r = dot(Q[:, i], v)
                R[i, j] += r
                v = v - r * Q[:, i]
        norm = sqrt(dot(v, v))
        if norm <= 1e-12 * size:
            raise np.linalg.LinAlgError(f"qr: column {j} is (numerically) linearly dependent "
                                        f"on the columns before it")
        R[j, j] = norm
        Q[:, j] = v / norm
    return Q, R


def solve_upper(R, y) -> np.ndarray:
    """x with R x = y for upper-triangular R (nonzero diagonal), by back substitution."""
    R = np.asarray(R, dtype=F64)
    k = R.shape[0]
    x = np.zeros(k, dtype=F64)
    for i in range(k - 1, -1, -1):
        s = fsum([float(y[i])] + [-float(R[i, j]) * float(x[j]) for j in range(i + 1, k)])
        x[i] = s / R[i, i]
    return x


def linspace(a: float, b: float, n: int) -> np.ndarray:
    """n points from a to b inclusive: a + k (b - a) / (n - 1), the ends exactly a and b."""
    if n == 1:
        return np.array([a], dtype=F64)
    k = np.arange(n, dtype=F64)
    out = a + k * ((b - a) / (n - 1))
    out[-1] = b
    return out
