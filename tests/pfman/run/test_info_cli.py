"""`pfman info FILE`: parameters, memory map, bytes free, cycles per region."""

import json
from pathlib import Path

from pfman.cli import main

CORPUS = Path(__file__).parents[3] / "pfman" / "corpus"


def test_info_lists_parameters_memory_and_cost(capsys):
    assert main(["info", str(CORPUS / "brick.pf"), "--set", "Ka=0.5", "--light",
                 str(CORPUS / "ambientlight.pf"), "--light",
                 f"{CORPUS / 'pointlight.pf'}:from=1,2,-1"]) == 0
    out = capsys.readouterr().out
    assert "surface brick" in out
    assert "brick_color   input   uniform  float[3]" in out and "default (0.6, 0.15, 0.1)" in out
    assert "pixel memory map of surface 'brick'" in out
    assert "bytes free:" in out and "of 256" in out
    assert "time per 128x64 region (ambientlight, pointlight; exact math):" in out


def test_info_json_matches_allocation_and_changes_with_uniforms(capsys):
    import pfman as cc
    path = str(CORPUS / "mandelbrot_float.pf")
    used = cc.compile_file(path).allocation.used_bytes
    runs = {}
    for n in (8, 16):
        assert main(["info", path, "--json", "--set", f"max_iterations={n}"]) == 0
        runs[n] = json.loads(capsys.readouterr().out)
    assert runs[8]["bytes_free"] == 256 - used
    # uniform loop: twice the iterations, about twice the loop's cycles
    assert 1.5 < runs[16]["cycles"] / runs[8]["cycles"] < 2.1
    import fixedfloat as ff
    assert runs[8]["us"] == round(runs[8]["cycles"] * 1e6 / ff.CLOCK_HZ, 2)


def test_info_errors(capsys):
    assert main(["info", str(CORPUS / "matte.pf"), "--set", "Kx=1"]) == 1
    assert "no parameter 'Kx'" in capsys.readouterr().err
    assert main(["info", str(CORPUS / "matte.pf"), "--set", "Ka"]) == 2
    assert "--set expects name=value" in capsys.readouterr().err
