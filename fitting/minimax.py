"""Discrete (weighted) minimax fitting with nlopt, as a linear program.

Problem: given a design matrix M (m x k) and target b (m), find c minimising
max_i |(M c - b)_i|.  Written as the LP

    minimise t   subject to   -t <= (M c - b)_i <= t   for every grid point i,

and solved with nlopt's LD_SLSQP (gradients are constant).  The best point visited
(smallest max |M c - b|) is returned, also when SLSQP stops with RoundoffLimited.  Two things make SLSQP
reach the true optimum instead of stalling: (1) the columns are preconditioned by
a QR factorisation M = Q R and the solver works on z = R c (orthonormal columns),
(2) the problem is scaled so the least-squares start point has error 1.

``fit_relative`` builds M and b for relative error of a form y = A + B P(T):
    r(x) = (y(x) - f(x)) / f(x) = sum_j c_j B(x) phi_j(T(x)) / f(x) - (f(x) - A(x)) / f(x)
and alternates LP solves with grid refinement (points where the error on a much
finer grid has the largest local extrema beyond the LP optimum are added) until the
fine-grid maximum equals the LP optimum to 1e-6 relative (or float64 noise, NOISE) --
a discrete analogue of the Remez exchange.

Machine independence: every matrix product, factorisation and solve goes through
fitting.linalg (elementwise float64 in a fixed order, math.fsum), never BLAS/LAPACK; grids
come from linalg.linspace and chebyshev.nodes; ties in the choice of refinement points are
broken by a stable sort.  nlopt's SLSQP is self-contained C (no BLAS) and gets the same
inputs everywhere, so the whole fit is the same computation on every machine.
"""
import nlopt
import numpy as np

from . import chebyshev, linalg

# float64 evaluation noise of a relative error: below this, grid refinement stops.
NOISE = 1e-15


def minimax_lp(M, b, maxeval=3000):
    """Return (c, t): c minimising max|M c - b| over the rows, and that maximum."""
    M = np.asarray(M, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    Q, R = linalg.qr(M)
    z0 = linalg.rmatvec(Q, b)
    scale = np.max(np.abs(linalg.matvec(Q, z0) - b))
    if scale == 0.0:
        return linalg.solve_upper(R, z0), 0.0
    bs = b / scale
    k = M.shape[1]
    m = M.shape[0]
    G = np.vstack([np.hstack([Q, -np.ones((m, 1))]), np.hstack([-Q, -np.ones((m, 1))])])

    def objective(v, grad):
        if grad.size:
            grad[:] = 0.0
            grad[-1] = 1.0
        return v[-1]

    best = {"err": np.inf, "z": z0 / scale}

    def constraints(result, v, grad):
        r = linalg.matvec(Q, v[:k]) - bs
        err = np.max(np.abs(r))
        if err < best["err"]:
            best["err"], best["z"] = err, v[:k].copy()
        result[:m] = r - v[-1]
        result[m:] = -r - v[-1]
        if grad.size:
            grad[:] = G

    opt = nlopt.opt(nlopt.LD_SLSQP, k + 1)
    opt.set_min_objective(objective)
    opt.add_inequality_mconstraint(constraints, np.full(2 * m, 1e-14))
    opt.set_ftol_rel(1e-13)
    opt.set_xtol_rel(1e-13)
    opt.set_maxeval(maxeval)
    v0 = np.concatenate([z0 / scale, [1.0 + 1e-9]])
    try:
        opt.optimize(v0)
    except nlopt.RoundoffLimited:
        pass  # SLSQP at the limit of float64; keep the best point it visited
    z = best["z"] * scale
    c = linalg.solve_upper(R, z)
    return c, float(np.max(np.abs(linalg.matvec(M, c) - b)))


def local_extrema(e):
    """Indices of local maxima of |e| (endpoints included)."""
    a = np.abs(e)
    inner = np.nonzero((a[1:-1] >= a[:-2]) & (a[1:-1] >= a[2:]))[0] + 1
    return np.unique(np.concatenate([[0, len(a) - 1], inner]))


class RelativeProblem:
    """Relative-error fit of form (T, A, B) to f on x in [xa, xb] (f nonzero on the grid).

    ``fixed`` maps monomial index -> fixed value; the remaining indices in range(n)
    are free.  The basis of the free part is Chebyshev (all free) or monomial.
    """

    def __init__(self, form, f, xa, xb, n, grid=1200, fine=60001):
        self.form, self.f, self.n = form, f, n
        self.xa, self.xb = xa, xb
        self.grid = self._clean(chebyshev.nodes(xa, xb, grid))
        fx = np.concatenate([linalg.linspace(xa, xb, fine), chebyshev.nodes(xa, xb, fine)])
        self.fine = self._clean(np.unique(fx))
        ta, tb = form.T(np.array([xa, xb], dtype=np.float64))
        self.ta, self.tb = min(ta, tb), max(ta, tb)

    def _clean(self, x):
        fx = self.f(x)
        return x[(fx != 0) & (self.form.B(x) != 0)]

    def pieces(self, x, fixed, basis):
        """Design matrix and target at points x for the free coefficients."""
        F = self.form
        fx = self.f(x)
        T, A, B = F.T(x), F.A(x), F.B(x)
        target = (fx - A) / fx
        powers = [np.ones_like(T)]
        for _ in range(1, self.n):
            powers.append(powers[-1] * T)       # T^j by repeated products (not np.power)
        for j, v in fixed.items():
            target = target - v * B * powers[j] / fx
        free = [j for j in range(self.n) if j not in fixed]
        if basis == "chebyshev":
            assert not fixed
            Phi = chebyshev.basis(T, self.ta, self.tb, self.n)
        else:
            Phi = np.stack([powers[j] for j in free], axis=1)
        return Phi * (B / fx)[:, None], target, free

    def relative_error(self, coef, x):
        """Signed relative error (y - f)/f of the float64 form with monomial coef."""
        fx = self.f(x)
        return (self.form.value64(coef, x) - fx) / fx

    def solve(self, fixed=None, basis="monomial", rounds=6):
        """Minimax over the free coefficients; returns (monomial coef, max rel error)."""
        fixed = dict(fixed or {})
        pts = self.grid
        for _ in range(rounds):
            M, b, free = self.pieces(pts, fixed, basis)
            z, t = minimax_lp(M, b)
            coef = self._assemble(z, fixed, free, basis)
            e = self.relative_error(coef, self.fine)
            emax = float(np.max(np.abs(e)))
            if emax <= t * (1 + 1e-6) + NOISE:
                break
            idx = local_extrema(e)
            idx = idx[np.abs(e[idx]) > t]
            idx = idx[np.argsort(-np.abs(e[idx]), kind="stable")[: 4 * len(free)]]
            pts = np.unique(np.concatenate([pts, self.fine[idx]]))
        return coef, emax

    def _assemble(self, z, fixed, free, basis):
        if basis == "chebyshev":
            return chebyshev.to_monomial(z, self.ta, self.tb)
        coef = np.zeros(self.n)
        for j, v in fixed.items():
            coef[j] = v
        coef[free] = z
        return coef
