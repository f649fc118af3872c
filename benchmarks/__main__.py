"""``python -m benchmarks [--out DIR]``: run every benchmark, print and save JSON."""

from __future__ import annotations

import argparse
import importlib
import json
from pathlib import Path

MODULES = ("bench_table", "bench_fixed", "bench_float", "bench_math", "bench_brick", "bench_frame")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks")
    p.add_argument("--out", type=Path, default=Path("benchmarks/out"))
    p.add_argument("only", nargs="*", help="benchmark modules to run (default: all present)")
    args = p.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for name in args.only or MODULES:
        try:
            mod = importlib.import_module(f"benchmarks.{name}")
        except ModuleNotFoundError as e:
            if e.name == f"benchmarks.{name}":
                print(f"skipping {name}: not present")
                continue
            raise
        result = mod.run()
        text = json.dumps(result, indent=2)
        (args.out / f"{name}.json").write_text(text + "\n")
        print(text)
        if hasattr(mod, "table"):                   # a text form of the same numbers
            (args.out / f"{name}.txt").write_text(mod.table(result) + "\n")
            print(mod.table(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
