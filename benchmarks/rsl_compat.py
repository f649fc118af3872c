"""How many RenderMan shaders of a folder pfman takes: ``pfman check``,
``pfman compile --emit ir``, ``pfman info`` and a run on a region.

    python -m benchmarks.rsl_compat FOLDER [-I DIR]... [--json OUT]

Every ``*.sl`` file under FOLDER that defines a shader (a ``surface``,
``light``, ``displacement``, ``volume``, ``atmosphere``, ``imager`` or
``interior``/``exterior`` definition at the start of a line) is taken
through the four stages in order; a stage runs only when the one before it
passed.  The three commands run in this process through ``pfman.cli.main``
(stdout and stderr captured); the run is ``pfman.runtime.region_cost`` of the
compiled shader (a surface with the standard lights).  Each stage ends as

* ``ok``        -- exit code 0 (the run: no exception);
* ``refused``   -- exit code 1 with diagnostics (the number of ``error:``
  lines is kept: a refusal should be one clear diagnostic);
* ``traceback`` -- an exception escaped (always a bug).

The report lists, per shader, the first failing stage and its first error
line, and the totals.  Include paths: each ``-I DIR`` (relative to FOLDER
when not absolute) is passed to the commands that take one; the shader's own
folder is searched by pfman itself.  This script holds no shader text; the
shaders are the caller's.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import json
import re
import sys
import traceback
from pathlib import Path

SHADER_DEFINITION = re.compile(r"^\s*(surface|light|displacement|volume|atmosphere|imager|"
                               r"interior|exterior)\s+\w+\s*\(", re.MULTILINE)
STAGES = ("check", "compile", "info", "run")


def _cli(argv: list) -> tuple:
    """(status, stdout, stderr) of ``pfman.cli.main(argv)``; status "traceback"
    when an exception escaped it."""
    from pfman import cli
    out, err = io.StringIO(), io.StringIO()
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = cli.main(argv)
    except Exception:                                     # noqa: BLE001 (measured)
        return "traceback", out.getvalue(), traceback.format_exc()
    status = "ok" if code == 0 else "refused"
    return status, out.getvalue(), err.getvalue()


def _run(path: Path, includes: list) -> tuple:
    """The run stage: compile in-process and shade one small region."""
    from pfman import CompileError, compile_file
    from pfman.runtime import region_cost
    try:
        try:
            compiled = compile_file(str(path), include_paths=includes)
        except TypeError:                                 # a pfman without include paths
            compiled = compile_file(str(path))
        cycles, us = region_cost(compiled)
    except CompileError as error:
        return "refused", "", str(error)
    except Exception:                                     # noqa: BLE001 (measured)
        return "traceback", "", traceback.format_exc()
    return "ok", f"{cycles} cycles", ""


def _include_flags(includes: list, stage: str) -> list:
    if stage not in ("check", "compile", "info"):
        return []
    if not _takes_include(stage):
        return []
    return [flag for d in includes for flag in ("-I", d)]


def _takes_include(stage: str) -> bool:
    from pfman import cli
    parser = cli.build_parser()
    sub = parser._subparsers._group_actions[0].choices.get(stage)     # argparse internals
    return sub is not None and any("-I" in a.option_strings for a in sub._actions)


def measure(folder: Path, includes: list) -> dict:
    rows = []
    for path in sorted(folder.rglob("*.sl")):
        text = path.read_text(errors="replace")
        if not SHADER_DEFINITION.search(text):
            continue
        row = {"file": str(path.relative_to(folder)), "stages": {}, "first_failure": None}
        for stage in STAGES:
            flags = _include_flags(includes, stage)
            if stage == "check":
                status, _, err = _cli(["check", *flags, str(path)])
            elif stage == "compile":
                status, _, err = _cli(["compile", *flags, str(path), "--emit", "ir"])
            elif stage == "info":
                status, _, err = _cli(["info", *flags, str(path)])
            else:
                status, _, err = _run(path, includes)
            errors = len(re.findall(r"(?m)^\S.*?: error: ", err))
            row["stages"][stage] = {"status": status, "errors": errors}
            if status != "ok":
                first = err.strip().splitlines()[-1] if status == "traceback" else next(
                    (line for line in err.splitlines() if ": error: " in line), err.strip()[:200])
                row["first_failure"] = {"stage": stage, "status": status, "errors": errors,
                                        "message": first}
                break
        rows.append(row)
    totals = {stage: sum(1 for r in rows if r["stages"].get(stage, {}).get("status") == "ok")
              for stage in STAGES}
    tracebacks = sum(1 for r in rows for s in r["stages"].values() if s["status"] == "traceback")
    multi = [r["file"] for r in rows if r["first_failure"] and r["first_failure"]["errors"] > 1]
    return {"folder": str(folder), "shaders": len(rows), "passed": totals,
            "all_four": totals["run"], "tracebacks": tracebacks,
            "refusals_with_several_errors": multi, "rows": rows}


def render(report: dict) -> str:
    n = report["shaders"]
    lines = [f"{n} shaders in {report['folder']}"]
    for stage in STAGES:
        k = report["passed"][stage]
        lines.append(f"  {stage:<8} {k:>3} / {n}  ({100 * k / max(n, 1):.0f}%)")
    lines.append(f"  tracebacks: {report['tracebacks']}; refusals with more than one error: "
                 f"{len(report['refusals_with_several_errors'])}")
    lines.append("failures:")
    for row in report["rows"]:
        f = row["first_failure"]
        if f:
            lines.append(f"  {row['file']}: {f['stage']} {f['status']} ({f['errors']} errors): "
                         f"{f['message']}")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.rsl_compat")
    parser.add_argument("folder", type=Path)
    parser.add_argument("-I", dest="includes", action="append", default=[], metavar="DIR")
    parser.add_argument("--json", type=Path, default=None, metavar="OUT")
    args = parser.parse_args(argv)
    includes = [str(d if Path(d).is_absolute() else args.folder / d) for d in args.includes]
    report = measure(args.folder, includes)
    sys.stdout.write(render(report))
    if args.json is not None:
        args.json.write_text(json.dumps(report, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
