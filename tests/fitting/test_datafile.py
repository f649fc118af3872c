"""The committed data file loads, is self-consistent, and its errors are reproduced."""
import numpy as np
import pytest

from fitting import kernels, measure
from fitting.datafile import load
from fitting.functions import BY_NAME, SPECS, bits_f32
from fitting.ulp import ulp_error

DOC = load()
ENTRIES = [(s.name, v) for s in SPECS for v in ("exact", "fast")]


def test_all_functions_present():
    assert set(DOC["functions"]) == {s.name for s in SPECS}


@pytest.mark.parametrize("name,variant", ENTRIES)
def test_coefficients_bits_match_hex(name, variant):
    e = DOC["functions"][name][variant]
    assert e["terms"] == len(e["coefficients"])
    for c in e["coefficients"]:
        assert float(bits_f32(int(c["bits"], 16))) == float.fromhex(c["hex"])
    spec = BY_NAME[name]
    assert float.fromhex(e["domain"]["lo"]) == float(spec.lo)
    assert float.fromhex(e["domain"]["hi"]) == float(spec.hi)


@pytest.mark.parametrize("name,variant", ENTRIES)
def test_recorded_max_reproduced(name, variant):
    e = DOC["functions"][name][variant]
    spec = BY_NAME[name]
    err = e["error"]
    # at the recorded worst input the evaluator gives the recorded max ...
    u = np.array([float.fromhex(err["argmax_u"])], dtype=np.float32)
    got = ulp_error(kernels.evaluate(e, u), spec.reference(u.astype(np.float64)))[0]
    assert float(f"{got:.6g}") == err["max_ulp"]
    # ... and nowhere on a fixed-seed sample is it exceeded
    x = measure.sample(spec, n=1 << 17, seed=7)
    e_s = ulp_error(kernels.evaluate(e, x), spec.reference(x.astype(np.float64)))
    # max_ulp is recorded to 6 significant digits: allow half a unit of the 6th
    assert np.max(e_s) <= err["max_ulp"] * (1 + 5e-6)


@pytest.mark.parametrize("name", [s.name for s in SPECS if s.symmetric])
def test_negative_half_is_mirrored(name):
    spec = BY_NAME[name]
    x = measure.sample(spec, n=1 << 16, seed=3)
    x = x[x != 0]  # at u = +-0 only the sign of the zero result may differ
    for variant in ("exact", "fast"):
        e = DOC["functions"][name][variant]
        yp, yn = kernels.evaluate(e, x), kernels.evaluate(e, -x)
        odd = "odd" in e["form"]
        want = (-yp if odd else yp).view(np.uint32)
        assert np.array_equal(yn.view(np.uint32), want)


@pytest.mark.parametrize("name", ["log2", "ln"])
def test_exhaustive_log_kernels(name):
    """The log kernels' domain is small (8.4M floats): re-measure it all."""
    spec = BY_NAME[name]
    entries = [DOC["functions"][name][v] for v in ("exact", "fast")]
    (res,) = measure.exhaustive([(spec, entries)], processes=1)
    for e, st in zip(entries, res):
        assert float(f"{st[0]:.6g}") == e["error"]["max_ulp"]
        assert float(f"{st[2] / st[4]:.6g}") == e["error"]["mean_ulp"]
        assert st[4] == e["error"]["inputs_measured"]


def test_one_point_five_x_exact_on_log_domain():
    spec = BY_NAME["log2"]
    (a, b), = measure.segments(spec)
    u = np.arange(a, b, dtype=np.uint32).view(np.float32)
    x = u - np.float32(1.0)
    assert np.array_equal((x.astype(np.float64) - 1.0 + 1.0), x.astype(np.float64))
    assert np.array_equal((np.float32(1.5) * x).astype(np.float64), 1.5 * x.astype(np.float64))
    assert np.array_equal(x.astype(np.float64), u.astype(np.float64) - 1.0)  # Sterbenz
