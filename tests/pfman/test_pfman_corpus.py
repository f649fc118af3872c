"""The shader corpus (pfman/corpus/*.pf) checks clean, and its AST dumps match
the golden files in tests/pfman/golden/.

Regenerate the golden files after an intended change of the AST or the dump
format with:

    PFMAN_UPDATE_GOLDEN=1 .venv/bin/python -m pytest tests/pfman/test_pfman_corpus.py

and review the diff before committing.
"""
import os
from pathlib import Path

import pytest

import pfman
from pfman.dump import dump_ast

CORPUS = sorted((Path(pfman.__file__).parent / "corpus").glob("*.pf"))
GOLDEN = Path(__file__).parent / "golden"
EXPECTED_SHADERS = {
    "brick", "fancybrick", "ripple", "woodplanks", "mandelbrot_fixed", "mandelbrot_float",
    "constant", "matte", "metal", "plastic", "paintedplastic",
    "ambientlight", "distantlight", "pointlight", "spotlight",
    "pf_brick", "pf_plastic", "pf_pointlight",
}


def test_corpus_is_complete():
    assert EXPECTED_SHADERS <= {p.stem for p in CORPUS}


@pytest.mark.parametrize("path", CORPUS, ids=[p.stem for p in CORPUS])
def test_corpus_checks_clean(path):
    result = pfman.check_source(path.read_text(), path.name)
    assert result.ok, result.render()
    # No corpus shader currently needs a warning; if one ever does, justify it
    # in a comment in the shader and list it here.
    assert not result.warnings, result.render()
    assert [s.name for s in result.program.shaders] == [path.stem]


@pytest.mark.parametrize("path", CORPUS, ids=[p.stem for p in CORPUS])
def test_corpus_golden_ast(path):
    result = pfman.parse_source(path.read_text(), path.name)
    assert result.ok, result.render()
    dumped = dump_ast(result.program)
    golden = GOLDEN / (path.stem + ".ast")
    if os.environ.get("PFMAN_UPDATE_GOLDEN"):
        GOLDEN.mkdir(exist_ok=True)
        golden.write_text(dumped)
    assert golden.exists(), f"missing {golden}; run with PFMAN_UPDATE_GOLDEN=1 to create it"
    assert dumped == golden.read_text(), (f"AST dump of {path.name} changed; if intended, regenerate with "
                                          f"PFMAN_UPDATE_GOLDEN=1")


def test_globals_used_renderman_style():
    path = next(p for p in CORPUS if p.stem == "brick")
    shader = pfman.check_source(path.read_text(), path.name).program.shaders[0]
    used = shader.globals_used
    # read directly
    assert {"s", "t", "N", "I", "Os"} <= set(used)
    assert used["Ci"].written and used["Oi"].written
    assert not used["Ci"].read
    # read implicitly by diffuse() (it loops over the lights)
    assert used["L"].via == "diffuse" and used["Cl"].via in ("ambient", "diffuse")
    assert "Cs" not in used and "u" not in used and "dPdu" not in used
    assert not any(u.explicit for u in used.values())


def test_globals_used_pfman_style():
    path = next(p for p in CORPUS if p.stem == "pf_brick")
    shader = pfman.check_source(path.read_text(), path.name).program.shaders[0]
    used = shader.globals_used
    assert all(used[name].explicit for name in ("s", "t", "N", "I", "Cs", "Os", "Ci", "Oi"))
    assert used["s"].type.is_fixed and not used["s"].uniform
