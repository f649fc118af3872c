"""``python -m fixedfloat.verify KIND [options]``: the command line of ``run``.

Exit status: 0 when the campaign is ok, 1 when it found mismatches (or stopped at one, or
is not complete yet),
2 for a usage error (a bad format name, op, mode, ...), 3 when a chunk failed for good.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .run import ChunkFailed, run, write


def _parser():
    p = argparse.ArgumentParser(prog="python -m fixedfloat.verify",
                                description="Verification campaigns: chunked, resumable, on local "
                                            "processes or dask.distributed.")
    p.add_argument("kind", choices=("ops", "fixed", "math"))
    p.add_argument("--format", dest="formats",
                   help="comma-separated: binary16, bfloat16, binary32, binary64, float<E,M>, "
                        "fixed<S,E>, ufixed<S,E>")
    p.add_argument("--ops", help="ops: add,sub,mul,div,sqrt; fixed: add,sub,mul,div,mod,min,max,"
                                 "neg,abs,sqrt,cast (default: all)")
    p.add_argument("--modes", help="rounding modes, comma-separated, or 'all' (default)")
    p.add_argument("--ftz", choices=("off", "on", "both"), help="ops: flush-to-zero (default off)")
    p.add_argument("--overflows", help="fixed casts: wrap,saturate or 'all' (default)")
    p.add_argument("--against", help="ops: auto, numpy, int, rational, microcode; "
                                     "fixed: reference, microcode")
    p.add_argument("--engine", choices=("fast", "microcode"), help="the engine under test (fast)")
    p.add_argument("--exhaustive", action="store_true", help="every operand (pair): formats <= 16 bits")
    p.add_argument("--cases", type=int, help="random cases per task beyond the boundary patterns")
    p.add_argument("--functions", help="math: comma-separated mathlib functions (default: all one-argument ones)")
    p.add_argument("--variants", help="math: exact,fast (default both)")
    p.add_argument("--interval", help="math: LO,HI instead of the reduced domain "
                                      "(--interval=-0.5,0.5 for a negative LO)")
    p.add_argument("--max-ulp", type=float, help="math: inputs above this ulp error are mismatches")
    p.add_argument("--faithful", action="store_true",
                   help="math: results that are not faithfully rounded are mismatches")
    p.add_argument("--seed", type=int)
    p.add_argument("--chunk-size", type=int)
    p.add_argument("--max-failures", type=int, help="failing cases kept per task (10)")
    p.add_argument("--under-test", help="module:callable replacing the engine (fixedfloat.verify.hooks)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, help="local processes (default: all cores; 1: this process)")
    where.add_argument("--dask", help="tcp://HOST:8786 (a running scheduler) or local:N (a LocalCluster)")
    p.add_argument("--checkpoint", type=Path, help="resume from / append to this file")
    p.add_argument("--stop-at-first", action="store_true", help="stop at the first chunk with a mismatch")
    p.add_argument("--max-chunks", type=int, help="run at most N more chunks now (with --checkpoint: "
                                                  "a campaign in slices)")
    p.add_argument("--out", type=Path, help="write FILE.json, FILE.md and FILE.timings.json")
    p.add_argument("--quiet", action="store_true", help="no progress bar (for logs)")
    return p


def spec_from_args(a) -> dict:
    spec = {"kind": a.kind}
    if a.formats:
        spec["formats"] = a.formats          # parsed (and checked) by the kind
    for key in ("ops", "modes", "ftz", "overflows", "against", "engine", "cases", "functions",
                "variants", "seed", "chunk_size", "max_failures", "under_test"):
        v = getattr(a, key)
        if v is not None:
            spec[key] = v
    if a.exhaustive:
        spec["exhaustive"] = True
    if a.interval:
        spec["interval"] = [float(v) for v in a.interval.split(",")]
    if a.max_ulp is not None:
        spec["max_ulp"] = a.max_ulp
    if a.faithful:
        spec["faithful"] = True
    return spec


def main(argv=None) -> int:
    p = _parser()
    a = p.parse_args(argv)
    from .formats import parse_formats
    try:
        spec = spec_from_args(a)
        if "formats" in spec:
            from .formats import format_name
            spec["formats"] = [format_name(f) for f in parse_formats(spec["formats"])]
        result = run(spec, workers=a.workers, dask=a.dask, checkpoint=a.checkpoint,
                     quiet=a.quiet, stop_at_first=a.stop_at_first,
                     max_chunks=a.max_chunks)
    except ValueError as e:
        p.error(str(e))
    except ChunkFailed as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    doc = result.document
    if a.out:
        write(a.out, result)
    else:
        print(json.dumps({k: doc[k] for k in ("kind", "cases", "mismatches", "ok", "complete",
                                               "first_failures")}, indent=1))
    t = result.timings
    state = "ok" if doc["ok"] else ("NOT OK" if doc["mismatches"] or doc["stopped_at"] else
                                    f"incomplete ({doc['chunks']['merged']} of "
                                    f"{doc['chunks']['count']} chunks)")
    print(f"verify {doc['kind']}: {doc['cases']} cases, {doc['mismatches']} mismatches, "
          f"{state}; {t['wall_s']:.1f} s on {t['workers']} "
          f"{t['backend']} worker(s), {t['chunks_run']} chunks run, {t['chunks_resumed']} resumed",
          file=sys.stderr)
    return 0 if doc["ok"] else 1
