"""The exhaustive measurement's speed-ups (fused sweeps, pool scheduling) change no number."""
import numpy as np

from fitting import kernels, measure
from fitting.datafile import load
from fitting.functions import BY_NAME
from fitting.ulp import ulp_error

DOC = load()
SUB = measure.SUB


def entries(name):
    return [DOC["functions"][name][v] for v in ("exact", "fast")]


def lone(name, start, stop):
    """Reference: one spec alone, slices of SUB from start, merged in order."""
    spec, ents = BY_NAME[name], entries(name)
    acc = [None, None]
    for a in range(start, stop, SUB):
        x = np.arange(a, min(a + SUB, stop), dtype=np.uint32).view(np.float32)
        f = spec.reference(x.astype(np.float64))
        st = measure.stats([kernels.evaluate(e, x) for e in ents], f, x, spec.below(x, f))
        acc = [measure.merge(r, s) for r, s in zip(acc, st)]
    return acc


def test_fused_sweep_matches_lone_sweeps():
    # atan_r's domain ends at 0x3f000000 (1/2), inside atan's: the fused sweep must
    # give atan_r its own one-element last slice and atan the whole range.
    start = 0x3f000000 - 2 * SUB
    members = [(entries("atan"), start, 0x3f000000 + SUB + 77),
               (entries("atan_r"), start, 0x3f000001)]
    got = measure._sweep(("atan", members))
    assert got[0] == lone("atan", start, 0x3f000000 + SUB + 77)
    assert got[1] == lone("atan_r", start, 0x3f000001)
    # and against a flat computation (sum only to rounding: different grouping)
    x = np.arange(start, 0x3f000001, dtype=np.uint32).view(np.float32)
    for e, st in zip(entries("atan_r"), got[1]):
        err = ulp_error(kernels.evaluate(e, x), BY_NAME["atan_r"].reference(x.astype(np.float64)))
        assert st[0] == np.max(err) and st[4] == len(x)
        assert st[1] == int(x[np.argmax(err)].view(np.uint32))
        # the sum truncates each error to 2^-32 ulp (measure.exact_sum)
        assert abs(st[2] - np.sum(err)) <= len(x) * 2.0 ** -32 + 1e-9 * np.sum(err)


def test_fusion_only_for_shared_reference():
    jobs = [(BY_NAME[n], entries(n)) for n in ("atan", "atan_r", "log2", "ln")]
    fused = measure.fused_tasks(jobs)
    n_atan = len(list(measure.tasks(*jobs[0])))
    n_r = len(list(measure.tasks(*jobs[1])))
    n_logs = sum(len(list(measure.tasks(*j))) for j in jobs[2:])
    assert n_r < n_atan
    assert len(fused) == n_atan + n_logs
    shared = [owners for _, owners in fused if len(owners) == 2]
    assert len(shared) == n_r and all(o == [0, 1] for o in shared)


def test_result_independent_of_process_count():
    jobs = [(BY_NAME[n], entries(n)) for n in ("log2", "ln")]
    assert measure.exhaustive(jobs, processes=1) == measure.exhaustive(jobs, processes=2)


def test_stats_relative_error_edge_cases():
    # reference by exact rationals: |y - f| / |f|, 0 where y == f (also at f == 0)
    from fractions import Fraction
    x = np.array([0.0, 1.0, 2.0, 3.0], dtype=np.float32)
    f = np.array([0.0, 1.0, 2.0, 3.0])
    y0 = np.array([0.0, 1.0, 2.5, 3.0], dtype=np.float32)     # f == 0 and exact there
    y1 = np.array([2.0 ** -140, 1.0, 2.0, 3.0], dtype=np.float32)  # wrong where f == 0
    (m0, _, _, r0, n0), (m1, _, _, r1, _) = measure.stats([y0, y1], f, x)
    want = max(abs(Fraction(float(a)) - Fraction(b)) / Fraction(b)
               for a, b in zip(y0[1:], f[1:]))
    assert r0 == float(want) and n0 == 4
    assert r1 == np.inf
    assert m1 == 2.0 ** -140 / 2.0 ** -149   # ulp clamped to the subnormal spacing


def test_exact_sum_is_order_free_and_exact():
    rng = np.random.default_rng(8)
    e = rng.uniform(0, 3000, 1 << 16) ** rng.uniform(0.5, 1.5, 1 << 16)
    q = [int(np.floor(v * 2.0 ** 32)) for v in e]           # truncated to 2^-32, exactly
    want = sum(q) / 2 ** 32
    assert measure.exact_sum(e) == want == measure.exact_sum(e[::-1])
    assert measure.exact_sum(np.array([2.0 ** 40, 1.0])) == 2.0 ** 40 + 1.0   # big-int path


def test_below_rule_uses_the_lower_binade():
    # 2^u for tiny u < 0 is 1 - tiny: float64 rounds it to 1.0, the exact value is in
    # [1/2, 1), so an error is counted in ulps of 2^-24, not 2^-23
    spec = BY_NAME["exp2"]
    u = np.array([-1e-17, 1e-17, -0.25], dtype=np.float32)
    f = spec.reference(u.astype(np.float64))
    assert list(spec.below(u, f)) == [True, False, False]
    y = np.float32(1.0) - np.float32(2.0 ** -24)             # one ulp below 1
    assert ulp_error(np.array([y]), f[:1], spec.below(u[:1], f[:1]))[0] == 1.0
    assert ulp_error(np.array([y]), f[:1])[0] == 0.5
