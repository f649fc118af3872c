"""The preprocessor (pfman.preprocess): what the .sl cases cannot show --
rendered include chains, spans of macro output, # and ##, limits, -I / -D."""
from pathlib import Path

import pfman
from pfman import cli
from pfman.diagnostics import DiagnosticSink
from pfman.lexer import tokenize
from pfman.preprocess import MAX_INCLUDE_DEPTH, preprocess
from pfman.source import SourceFile


def _texts(text, defines=None, include_paths=(), name="t.sl"):
    sink = DiagnosticSink()
    tokens = preprocess(tokenize(SourceFile(name, text), sink), sink, include_paths, defines)
    return [t.text for t in tokens if t.kind != "EOF"], sink


def test_object_and_function_macros_rescan_and_stop_at_themselves():
    texts, sink = _texts("#define a a + b\n#define b 2\n#define sq(x) ((x)*(x))\nsq(a) a\n")
    assert not sink.diagnostics
    assert texts == "( ( a + 2 ) * ( a + 2 ) ) a + 2".split()


def test_stringize_and_paste():
    texts, sink = _texts('#define str(x) #x\n#define cat(a, b) a ## b\nstr(P + 1) cat(col, or)\n')
    assert not sink.diagnostics
    assert texts == ['"P + 1"', "color"]


def test_function_macro_name_without_arguments_is_an_identifier():
    texts, _ = _texts("#define f(x) x\nf + 1\n")
    assert texts == ["f", "+", "1"]


def test_macro_output_takes_the_span_of_the_use():
    """A token from a macro body points at the macro's name where it is used
    (line 3 below), an argument's tokens at themselves."""
    sink = DiagnosticSink()
    src = SourceFile("m.sl", "#define BAD(x) (x + oops)\nsurface m()\n{ Ci = BAD(s); }\n")
    tokens = preprocess(tokenize(src, sink), sink)
    by_text = {t.text: t.span for t in tokens}
    assert (by_text["oops"].line, by_text["oops"].col) == (3, 8)
    assert (by_text["s"].line, by_text["s"].col) == (3, 12)
    result = pfman.check_source(src.text, "m.sl")
    (error,) = result.errors
    assert error.message == "undefined name 'oops'" and (error.line, error.col) == (3, 8)


def test_include_chain_is_rendered_innermost_first(tmp_path: Path):
    (tmp_path / "inner.h").write_text("float f(float x) { return x + nope; }\n")
    (tmp_path / "outer.h").write_text("// outer\n#include \"inner.h\"\n")
    main = tmp_path / "main.sl"
    main.write_text("#include \"outer.h\"\nsurface m() { Ci = f(s); }\n")
    result = pfman.check_file(str(main))
    (error,) = result.errors
    lines = error.render().splitlines()
    assert lines[0] == f"{tmp_path / 'inner.h'}:1:31: error: undefined name 'nope'"
    assert lines[3] == f"{tmp_path / 'outer.h'}:2:1: note: in the file included from here"
    assert lines[6] == f"{main}:1:1: note: in the file included from here"


def test_a_file_that_includes_itself_is_one_error(tmp_path: Path):
    (tmp_path / "self.h").write_text('#include "self.h"\n')
    main = tmp_path / "main.sl"
    main.write_text('#include "self.h"\nsurface m() { Ci = 0; }\n')
    result = pfman.check_file(str(main))
    assert [e.message for e in result.errors] == [
        f"#include nested more than {MAX_INCLUDE_DEPTH} deep (does 'self.h' include itself?)"]


def test_exponential_expansion_is_stopped():
    text = "".join(f"#define m{k} m{k + 1} m{k + 1}\n" for k in range(40)) + "m0\n"
    texts, sink = _texts(text)
    assert [d.message for d in sink.diagnostics] == [
        "macro expansion produces more than 1000000 tokens"]


def test_defines_and_include_paths_from_the_command_line(tmp_path: Path, capsys):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "k.h").write_text("#define KD 0.5\n")
    main = tmp_path / "main.sl"
    main.write_text("#include <k.h>\n#ifndef TINT\n#error TINT is not defined\n#endif\n"
                    "surface m(float Kd = KD) { Ci = TINT * Kd; }\n")
    assert cli.main(["check", str(main)]) == 1
    err = capsys.readouterr().err
    assert "cannot find include file 'k.h'" in err and "#error TINT is not defined" in err
    assert cli.main(["check", "-I", str(tmp_path / "lib"), "-D", "TINT=0.25", str(main)]) == 0
    assert cli.main(["compile", "-I", str(tmp_path / "lib"), "-DTINT", str(main), "--emit", "ir"]) == 0
    assert "Kd: uniform float = 0.5" in capsys.readouterr().out
