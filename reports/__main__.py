"""``python -m reports NAME [--json] [--out DIR]``: the paper's tables beside ours.

Names: ``table2`` (operation times), ``all`` (every report, written under
``--out``, default ``reports/out``).  Without ``--out`` a single report
prints Markdown (or JSON with ``--json``) to standard output.

Wall-clock figures: a report returns them under the top-level key ``"timings"``
and nowhere else.  With ``--out`` they go to ``NAME.timings.json``, so that
``NAME.json`` and ``NAME.md`` are golden data: byte-identical on every run, CPU,
BLAS kernel and thread count.  ``--json`` on standard output keeps them.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from pathlib import Path

#: report name -> module (reports.REPORTS).  Optional modules that are not
#: present yet are skipped by "all".
from . import REPORTS  # noqa: E402


def _load(name: str):
    return importlib.import_module(f"reports.{REPORTS[name]}")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m reports", description=__doc__.splitlines()[0])
    p.add_argument("name", choices=sorted(REPORTS) + ["all"])
    p.add_argument("--json", action="store_true", help="print JSON instead of Markdown")
    p.add_argument("--out", type=Path, help="write NAME.md, NAME.json (and images) here")
    args = p.parse_args(argv)
    names = list(REPORTS) if args.name == "all" else [args.name]
    if args.name == "all" and args.out is None:
        args.out = Path("reports/out")
    for name in names:
        try:
            mod = _load(name)
        except ModuleNotFoundError as e:
            if args.name == "all" and e.name and e.name.startswith("reports."):
                print(f"skipping {name}: not built yet", file=sys.stderr)
                continue
            raise
        data = mod.report()
        if args.out is not None:
            args.out.mkdir(parents=True, exist_ok=True)
            golden = {k: v for k, v in data.items() if k != "timings"}
            (args.out / f"{name}.json").write_text(json.dumps(golden, indent=2, sort_keys=True) + "\n")
            if "timings" in data:
                (args.out / f"{name}.timings.json").write_text(
                    json.dumps(data["timings"], indent=2, sort_keys=True) + "\n")
            (args.out / f"{name}.md").write_text(mod.markdown(golden))
            if hasattr(mod, "write"):
                mod.write(args.out, data)
            print(f"wrote {args.out / name}.md and .json")
        elif args.json:
            print(json.dumps(data, indent=2, sort_keys=True))
        else:
            print(mod.markdown({k: v for k, v in data.items() if k != "timings"}), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
