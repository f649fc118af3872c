"""The command line: exit codes, output format, `python -m pfman`."""
import subprocess
import sys
from pathlib import Path

import pfman
from pfman.cli import main

ROOT = Path(__file__).resolve().parents[2]
CORPUS = sorted((Path(pfman.__file__).parent / "corpus").glob("*.pf"))


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_check_clean_exits_0(capsys):
    assert main(["check"] + [str(p) for p in CORPUS]) == 0
    captured = capsys.readouterr()
    assert captured.err == "" and captured.out == ""


def test_check_warnings_only_exits_0(tmp_path, capsys):
    path = write(tmp_path, "warn.pf", "surface w() { float unused = 1; Ci = 0; }\n")
    assert main(["check", path]) == 0
    assert f"{path}:1:21: warning: unused variable 'unused'" in capsys.readouterr().err


def test_check_errors_exit_1_with_caret(tmp_path, capsys):
    path = write(tmp_path, "bad.pf", "surface b()\n{\n    Ci = nope;\n}\n")
    assert main(["check", path]) == 1
    err = capsys.readouterr().err
    assert err == f"{path}:3:10: error: undefined name 'nope'\n    Ci = nope;\n         ^\n"


def test_check_several_files_reports_all(tmp_path, capsys):
    bad1 = write(tmp_path, "a.pf", "surface a() { Ci = x; }\n")
    bad2 = write(tmp_path, "b.pf", "surface b() { Ci = y; }\n")
    assert main(["check", bad1, str(CORPUS[0]), bad2]) == 1
    err = capsys.readouterr().err
    assert "a.pf:1:20: error: undefined name 'x'" in err and "b.pf:1:20: error: undefined name 'y'" in err


def test_missing_file_exits_2(tmp_path, capsys):
    assert main(["check", str(tmp_path / "nope.pf")]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_usage_errors_exit_2(capsys):
    assert main([]) == 2
    assert main(["check"]) == 2
    assert main(["frobnicate"]) == 2
    assert main(["check", "--no-such-flag", "x.pf"]) == 2


def test_help_exits_0(capsys):
    assert main(["--help"]) == 0
    assert "check" in capsys.readouterr().out


def test_dump_widths(tmp_path, capsys):
    path = write(tmp_path, "w.pf", "surface w(uniform fixed<14,0> a = 1, b = 2)\n{\n    fixed<8,0> c = a + b;\n    Ci = c;\n}\n")
    assert main(["check", "--dump-widths", path]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "3:20-3:24  a + b  bottom-up fixed<15,0> [-16384, 16382]  final fixed<8,0>" in out
    assert any(line.startswith("3:5-3:5  c  ") for line in out) is False   # targets of = are not fixed reads
    assert any(" a  bottom-up fixed<14,0> [-8192, 8191]  final fixed<8,0>" in line for line in out)


def test_parse_dump_ast(tmp_path, capsys):
    path = write(tmp_path, "p.pf", "surface p() { Ci = 1 + 2 * 3; }\n")
    assert main(["parse", "--dump-ast", path]) == 0
    out = capsys.readouterr().out
    assert out == (
        "Program @1:1-1:32\n"
        "  items[0]: ShaderDef kind='surface' name='p' params=[] @1:1-1:31\n"
        "    body: Block @1:13-1:31\n"
        "      statements[0]: Assign op='=' @1:15-1:28\n"
        "        target: Name name='Ci' @1:15-1:16\n"
        "        value: Binary op='+' @1:20-1:28\n"
        "          left: NumberLit text='1' value=1 @1:20-1:20\n"
        "          right: Binary op='*' @1:24-1:28\n"
        "            left: NumberLit text='2' value=2 @1:24-1:24\n"
        "            right: NumberLit text='3' value=3 @1:28-1:28\n")


def test_parse_syntax_error_exits_1(tmp_path, capsys):
    path = write(tmp_path, "s.pf", "surface p() { Ci = ; }\n")
    assert main(["parse", "--dump-ast", path]) == 1
    assert "error: expected an expression" in capsys.readouterr().err


def test_python_dash_m(tmp_path):
    bad = write(tmp_path, "bad.pf", "surface b() { Ci = nope; }\n")
    clean = subprocess.run([sys.executable, "-m", "pfman", "check", str(CORPUS[0])],
                           cwd=ROOT, capture_output=True, text=True)
    assert clean.returncode == 0, clean.stderr
    broken = subprocess.run([sys.executable, "-m", "pfman", "check", bad], cwd=ROOT,
                            capture_output=True, text=True)
    assert broken.returncode == 1
    assert "error: undefined name 'nope'" in broken.stderr
    assert "Traceback" not in broken.stderr
