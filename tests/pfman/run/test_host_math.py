"""pfman.host: uniform math is the array's own (mathlib, sim.vector) and costs no
PE cycles; generated code runs in an explicit namespace and shows its lines in
tracebacks.  The case file states its expectations:
    // expect-same-bits: U V    outputs U (uniform) and V (varying) equal bit for bit
    // expect-near: U VALUE     output U within the variant's bound of VALUE
"""
import re
import traceback
from pathlib import Path

import numpy as np
import pytest

import fixedfloat as ff
import pfman
from pfman import codegen
from pfman.runtime import Shader
from sim import Region

CASE = Path(__file__).parent / "cases" / "uniform_math.pf"
CORPUS = Path(pfman.__file__).parent / "corpus"
#: relative error bounds: exact is faithfully rounded (< 1 ulp = 2**-23 relative,
#: doubled for the rounding of the operands); fast is mathlib's fast precision.
BOUND = {"exact": 2.0 ** -22, "fast": 2.0 ** -9}


def _expectations(text):
    same = re.findall(r"//\s*expect-same-bits:\s*(\w+)\s+(\w+)", text)
    near = [(n, float(v)) for n, v in re.findall(r"//\s*expect-near:\s*(\w+)\s+(\S+)", text)]
    return same, near


@pytest.fixture(scope="module")
def compiled():
    return pfman.compile_file(str(CASE))


@pytest.mark.parametrize("variant", ["exact", "fast"])
def test_uniform_and_varying_math_give_the_same_bits(compiled, variant):
    same, near = _expectations(CASE.read_text())
    assert len(same) >= 5 and len(near) == len(same)
    res = Shader(compiled, variant=variant).run(Region(4, 1), {}, [], {})
    bits = {k: np.asarray(v, dtype=np.float32).reshape(-1).view(np.uint32)
            for k, v in res.outputs.items()}
    for u, v in same:
        assert np.array_equal(bits[u], bits[v]), (variant, u, v, bits[u], bits[v])
    for name, want in near:
        got = float(np.asarray(res.outputs[name]).reshape(-1)[0])
        assert abs(got - want) <= BOUND[variant] * abs(want), (variant, name, got, want)


def test_host_math_charges_no_pe_cycles(compiled):
    """Generating the streams runs every uniform mathlib call on the host."""
    shader = Shader(compiled, variant="exact")
    with ff.count_cycles() as c:
        streams = shader.streams({})
    assert streams and c.cycles == 0 and not c.by_op
    spot = Shader(pfman.compile_file(str(CORPUS / "spotlight.pf")))   # uniform cos, cone cos
    with ff.count_cycles() as c:
        spot.streams({})
    assert c.cycles == 0


def test_generated_code_sees_only_its_namespace(compiled):
    gen = codegen.load_generator(compiled)
    names = set(gen.__globals__) - {"__builtins__", "generate"}
    assert {"h", "T", "Emitter", "Broadcast", "MathCall"} <= names
    assert not names & {"np", "ff", "codegen", "sys"}
    assert gen.__globals__["h"] is pfman.host


def test_a_traceback_through_generated_code_shows_the_generated_line():
    spot = Shader(pfman.compile_file(str(CORPUS / "spotlight.pf")))
    with pytest.raises(ValueError, match="expected 3 values") as raised:
        spot.streams({"from": (1.0, 2.0)})          # two numbers for a point
    text = "".join(traceback.format_exception(raised.value))
    assert 'File "<pfman generated light spotlight ' in text
    assert "H['from'] = h.value(U['from'], T[" in text     # the generated source line
