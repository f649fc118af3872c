"""The pfman back end: IR, SSA, lifetimes, pixel-memory allocation, `pfman compile`."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

import pfman  # noqa: E402
from pfman import cli  # noqa: E402
from pfman.allocate import MemoryBudgetError  # noqa: E402
from pfman.ir import If, Op, basic_blocks, sub_blocks, walk_ops  # noqa: E402

from backend_helpers import CASES, CORPUS, Clobbered, check_allocation_by_execution, expectations  # noqa: E402

CORPUS_IDS = [p.stem for p in CORPUS]


@pytest.fixture(scope="module")
def corpus():
    return {p.stem: pfman.compile_file(str(p)) for p in CORPUS}


def test_corpus_is_there():
    assert len(CORPUS) >= 18


# ---------------------------------------------------------------- SSA
def _all_values_defined(shader):
    counts = {}
    for op in walk_ops(shader.body):
        if op.result is not None and op.result.kind in ("var", "temp"):
            counts[id(op.result)] = counts.get(id(op.result), 0) + 1
    return counts


def _items(block):
    for item in block.items:
        yield item
        if not isinstance(item, Op):
            for sub in sub_blocks(item):
                yield from _items(sub)


@pytest.mark.parametrize("path", CORPUS + CASES, ids=CORPUS_IDS + [p.stem for p in CASES])
def test_ssa_each_name_assigned_once_and_phis_only_at_joins(path):
    compiled = pfman.compile_file(str(path), memory_bytes=4096)
    shader = compiled.ssa
    counts = _all_values_defined(shader)
    assert counts and max(counts.values()) == 1
    names = [op.result.name for op in walk_ops(shader.body) if op.result is not None and op.result.kind == "var"]
    assert len(names) == len(set(names)), "an SSA name is assigned twice"
    for item in _items(shader.body):
        if isinstance(item, Op):
            assert item.opcode != "phi", "a phi among ordinary ops"
        else:
            for phi in item.phis:
                assert phi.opcode == "phi" and len(phi.args) == 2
                # every phi merges versions of one source variable
                variables = {a.origin.symbol for a in phi.args if hasattr(a, "origin")}
                assert variables <= {phi.result.origin.symbol}
    from pfman.ssa import check_ssa
    assert check_ssa(shader) == []


@pytest.mark.parametrize("path", [p for p in CASES if expectations(p.read_text())["phis"] is not None],
                         ids=lambda p: p.stem)
def test_phis_at_joins(path):
    compiled = pfman.compile_file(str(path))
    expected = expectations(path.read_text())["phis"]
    got = sorted(phi.result.var for item in _items(compiled.ssa.body) if not isinstance(item, Op)
                 for phi in item.phis)
    assert got == expected


def test_figure10_phi_operands():
    """Seed Figure 10b: j2 = phi(i2, i3) -- from the then arm and from before the if."""
    path = next(p for p in CASES if p.stem == "live_fig10")
    shader = pfman.compile_file(str(path)).ssa
    region = next(item for item in shader.body.items if isinstance(item, If))
    assert region.varying
    (phi,) = region.phis
    from_then, from_before = phi.args
    then_defs = {id(op.result) for op in walk_ops(region.then) if op.result is not None}
    assert id(from_then) in then_defs
    before = [op.result for op in shader.body.items[:shader.body.items.index(region)]
              if isinstance(op, Op) and op.result is not None and op.result.var == "i"]
    assert from_before is before[-1]
    assert [v.name for v in (from_before, from_then, phi.result)] == ["i.2", "i.3", "i.4"]


# ---------------------------------------------------------------- liveness
@pytest.mark.parametrize("path", [p for p in CASES if expectations(p.read_text())["live"]], ids=lambda p: p.stem)
def test_live_intervals(path):
    compiled = pfman.compile_file(str(path))
    lt = compiled.lifetimes
    wanted = expectations(path.read_text())["live"]
    for name in {w[0] for w in wanted}:
        expected = sorted((a, b) for n, a, b in wanted if n == name)
        got = sorted((lt.point_span[w.start].line, lt.point_span[w.end].line)
                     for w in lt.webs if w.in_pixel_memory and w.name == name)
        assert got == expected, f"{name}: webs live on lines {got}, expected {expected}"


@pytest.mark.parametrize("name", CORPUS_IDS)
def test_max_live_is_the_brute_force_maximum(corpus, name):
    lt = corpus[name].lifetimes
    brute = max(sum(w.nbytes for w in lt.webs if w.in_pixel_memory and w.start <= p <= w.end)
                + lt.scratch.get(p, 0) for p in range(lt.points))
    assert lt.max_live()[0] == brute == corpus[name].allocation.max_live


# ---------------------------------------------------------------- allocation
@pytest.mark.parametrize("name", CORPUS_IDS)
def test_allocation_never_overlaps_two_live_values(corpus, name):
    alloc = corpus[name].allocation
    lt = corpus[name].lifetimes
    placed = [(w.start, w.end, alloc.web_address[w], w.nbytes, w.name) for w in lt.webs if w.in_pixel_memory]
    placed += [(p, p, at, n, "scratch") for p, (at, n) in alloc.scratch.items()]
    assert len(placed) == len([w for w in lt.webs if w.in_pixel_memory]) + len(alloc.scratch)
    for i, (s1, e1, a1, n1, w1) in enumerate(placed):
        assert alloc.fixed_bytes <= a1 and a1 + n1 <= alloc.used_bytes <= alloc.memory_bytes
        for s2, e2, a2, n2, w2 in placed[i + 1:]:
            if s1 <= e2 and s2 <= e1:
                assert a1 + n1 <= a2 or a2 + n2 <= a1, f"{w1} and {w2} overlap while both live"
    # the fixed area is packed without overlap
    spans = sorted((at, at + n) for _, _, at, n in alloc.fixed)
    assert all(a[1] <= b[0] for a, b in zip(spans, spans[1:]))


@pytest.mark.parametrize("name", CORPUS_IDS)
def test_allocation_keeps_every_value_until_its_last_read(corpus, name):
    assert check_allocation_by_execution(corpus[name]) > 0


@pytest.mark.parametrize("path", [p for p in CASES if p.stem != "over_budget"], ids=lambda p: p.stem)
def test_allocation_of_the_cases_keeps_every_value(path):
    assert check_allocation_by_execution(pfman.compile_file(str(path))) > 0


def test_execution_check_catches_a_bad_allocation(corpus):
    """The checker above can fail: squeeze two live webs onto one address."""
    compiled = pfman.compile_file(str(next(p for p in CORPUS if p.stem == "mandelbrot_fixed")))
    alloc, lt = compiled.allocation, compiled.lifetimes
    webs = [w for w in lt.webs if w.in_pixel_memory and w.name in ("zr", "zi")]
    assert len(webs) == 2
    for m in webs[1].members:
        alloc.address[m] = alloc.web_address[webs[0]]
    with pytest.raises(Clobbered):
        check_allocation_by_execution(compiled)


@pytest.mark.parametrize("name", CORPUS_IDS)
def test_allocation_within_ten_percent_of_max_live(corpus, name):
    alloc = corpus[name].allocation
    assert alloc.max_live <= alloc.peak <= 1.10 * alloc.max_live


def test_uniform_values_live_in_host_memory(corpus):
    c = corpus["mandelbrot_fixed"]
    uniform = [v for op in walk_ops(c.ssa.body) for v in [op.result] if v is not None and v.uniform]
    assert uniform
    for v in uniform:
        assert v in c.allocation.host_names and v not in c.allocation.address
    # the loop counter's versions share one host name (one phi web)
    names = {c.allocation.host_names[v] for v in uniform if v.var == "i"}
    assert len(names) == 1


def test_three_streams_for_a_surface(corpus):
    streams = [name for name, _ in corpus["brick"].ssa.streams()]
    assert streams == ["pre_illum", "illum", "post_illum"]
    assert [name for name, _ in corpus["pointlight"].ssa.streams()] == ["light"]
    assert basic_blocks(corpus["brick"].ssa.body)


# ---------------------------------------------------------------- errors
def test_over_budget_error_names_line_bytes_and_live_variables():
    path = next(p for p in CASES if p.stem == "over_budget")
    budget, where, needed, live = expectations(path.read_text())["budget"]
    with pytest.raises(MemoryBudgetError) as info:
        pfman.compile_file(str(path), memory_bytes=budget)
    text = str(info.value)
    header, line, caret = text.splitlines()[:3]
    assert header.startswith(str(path)[:-len(path.name)] + where + ": error:"), header
    assert f"needs {needed} bytes" in header and f"only {budget} are available" in header
    for item in live:
        assert item in header, item
    line_no, col = (int(x) for x in where.split(":")[1:])
    assert line == path.read_text().splitlines()[line_no - 1]
    assert caret == " " * (col - 1) + "^"
    # with enough memory it compiles, using exactly what the error said it needs
    assert pfman.compile_file(str(path), memory_bytes=needed).allocation.bytes_free == 0


def test_bad_memory_parameter():
    with pytest.raises(ValueError, match="memory_bytes"):
        pfman.compile_source("surface x() { Ci = 1; }", "x.pf", memory_bytes=0)


def test_source_errors_are_compile_errors():
    with pytest.raises(pfman.CompileError) as info:
        pfman.compile_source("surface x() { Ci = y; }", "x.pf")
    assert "x.pf:1:20: error: undefined name 'y'" in str(info.value)


# ---------------------------------------------------------------- parameter defaults
DEFAULT_CASES = [p for p in CASES if expectations(p.read_text())["defaults"]]


@pytest.mark.parametrize("path", DEFAULT_CASES, ids=[p.stem for p in DEFAULT_CASES])
def test_parameter_defaults_are_folded(path):
    import numpy as np
    from pfman.codegen import uniform_values
    from pfman.ir import Const
    want = expectations(path.read_text())["defaults"]
    compiled = pfman.compile_file(str(path))
    params = {p.name: p for p in compiled.ssa.params}
    for name, values in want.items():
        default = params[name].default
        if values is None:
            assert default is None, (name, default)
            with pytest.raises(ValueError, match=f"'{name}' of {compiled.name} has no constant default"):
                uniform_values(compiled)
            continue
        assert isinstance(default, Const), (name, default)
        got = np.asarray(default.value, dtype=np.float64).reshape(-1)
        assert np.array_equal(got.astype(np.float32), np.asarray(values, dtype=np.float32)), \
            (name, got, values)
        assert np.array_equal(got, got.astype(np.float32))      # binary32 values, exactly


# ---------------------------------------------------------------- CLI
@pytest.mark.parametrize("emit", ["ir", "ssa", "memory"])
def test_cli_compile_emits(emit, capsys):
    path = str(next(p for p in CORPUS if p.stem == "brick"))
    assert cli.main(["compile", path, "--emit", emit]) == 0
    out = capsys.readouterr().out
    if emit == "ir":
        assert "ss = copy s" in out and "phi" not in out
    elif emit == "ssa":
        assert "join: ss.3 = phi ss.2, ss.1" in out
    else:
        assert "working area" in out and "bytes used" in out


def test_cli_compile_over_budget(capsys):
    path = str(next(p for p in CASES if p.stem == "over_budget"))
    assert cli.main(["compile", path, "--memory", "40"]) == 1
    err = capsys.readouterr().err
    assert "needs 56 bytes" in err and "^" in err


def test_cli_compile_emits_python_and_stream(capsys):
    path = str(next(p for p in CORPUS if p.stem == "brick"))
    assert cli.main(["compile", path, "--emit", "python"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("# generated by pfman.codegen from surface brick") and "def generate(" in out
    assert cli.main(["compile", path, "--emit", "stream"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines and all(line.split("(")[0].isidentifier() for line in lines)   # one repr each
    assert any(line.startswith("EnablePush(") for line in lines)


# ---------------------------------------------------------------- Table 4
def test_table4_rows():
    from reports import table4
    from reports.paper import TABLE4
    data = table4.report()
    json.dumps(data)
    rows = {r["shader"]: r for r in data["rows"]}
    assert set(rows) == set(CORPUS_IDS)
    for r in rows.values():
        assert set(r) >= {"shader", "total", "varying", "allocated", "max_live", "bytes_free", "cycles", "us"}
        assert r["total"] >= r["varying"] >= r["allocated"] >= r["max_live"] > 0
        assert r["bytes_free"] == 256 - r["fixed"] - r["allocated"]
        assert isinstance(r["cycles"], int) and r["cycles"] > 0, r["shader"]   # region_cost ran
    assert {p["corpus"] for p in data["paper"]} <= set(rows)
    assert [(p["total"], p["varying"], p["allocated"]) for p in data["paper"]] == list(TABLE4.values())
    assert "simple brick" in table4.markdown(data)


def test_two_calls_of_one_shading_model_get_distinct_accumulators():
    source = ("surface two(float Kd = 0.5) {\n"
              "    Ci = Kd * diffuse(N) + (1 - Kd) * diffuse(normalize(N));\n}\n")
    compiled = pfman.compile_source(source, "two.pf")
    names = [op.result.name for op in walk_ops(compiled.ssa.body) if op.result is not None]
    assert len(names) == len(set(names))
    assert {"diffuse_sum.1", "diffuse2_sum.1"} <= set(names)
    assert [name for name, _ in compiled.ssa.streams()] == ["pre_illum", "illum", "post_illum"]


def test_recursion_error_names_the_line():
    source = ("float f(float x) { return x > 1 ? f(x - 1) : x; }\n"
              "surface r() {\n    Ci = f(s);\n}\n")
    try:
        pfman.compile_source(source, "r.pf")
    except pfman.CompileError as error:
        assert str(error).startswith("r.pf:")
        assert "recursi" in str(error)
    else:
        pytest.fail("a recursive function compiled")


def test_execution_check_catches_a_missing_loop_extension():
    """Without the loop extension, `limit` (read by each iteration's test) would
    be freed after its first read and its bytes reused inside the loop body."""
    from pfman.allocate import allocate
    compiled = pfman.compile_file(str(next(p for p in CASES if p.stem == "live_varying_while")))
    lt = compiled.lifetimes
    (web,) = [w for w in lt.webs if w.name == "limit"]
    reads = [lt.op_point[id(op)] for op in walk_ops(compiled.ssa.body)
             if any(a is web.members[0] for a in op.args)]
    assert web.end > max(reads)          # extended past its last read ...
    web.end = max(reads)                 # ... and without that:
    compiled.allocation = allocate(compiled.ssa, lt)
    with pytest.raises(Clobbered, match="limit"):
        check_allocation_by_execution(compiled)


def test_table4_counts_variables_once_and_temporaries_at_their_peak():
    """reports.table4's definitions, on a shader counted by hand:
    uniform parameters k (4) and c0 (12), uniform variable u (4); varying
    variables a (4, two SSA versions, counted once) and b (12); varying
    temporaries: broadcast k (4), broadcast c0 (12), then broadcast u (4) and
    the sum b + u (12) live together at `Ci = ...`: peak 16.  No uniform
    temporary (k + 1 is computed straight into u).  Standard globals s, Ci
    are the fixed area, outside the columns."""
    from reports.table4 import unallocated_bytes, unallocated_parts
    source = ("surface t4(float k = 2; color c0 = 1) {\n    float a = s * k;\n    a = a * a;\n"
              "    color b = c0 * a;\n    uniform float u = k + 1;\n    Ci = b + u;\n}\n")
    compiled = pfman.compile_source(source, "t4.pf")
    assert unallocated_parts(compiled) == {"uniform_variables": 4 + 12 + 4, "variables": 4 + 12,
                                           "temporaries": 16, "all_temporaries": 16}
    assert unallocated_bytes(compiled) == (20 + 16 + 16, 16 + 16)
