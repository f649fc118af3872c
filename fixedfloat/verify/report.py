"""The campaign document (JSON), its schema, and the Markdown summary.

The document is a pure function of the normalized spec and the chunk results merged in chunk
order, so it is byte-identical for any worker count and any engine placement; wall-clock
figures go to a separate timings object (``FILE.timings.json`` beside ``FILE.json``).

Schema ``fixedfloat.verify/1`` (JSON object; keys sorted when written):

* ``schema``: "fixedfloat.verify/1"; ``kind``: "ops" | "fixed" | "math";
* ``campaign``: the normalized spec (every default filled in; ``campaign.py`` and the kind
  modules document the fields); ``fingerprint``: sha256 of its canonical JSON;
* ``cases``: cases checked; ``mismatches``: cases that disagreed; ``ok``: no mismatch (and,
  against the other engine, equal cycles) and ``complete``;
* ``complete``: every chunk merged (not so after ``stop_at_first`` or a ``max_chunks``
  slice); ``stopped_at``: with ``stop_at_first``, the id of the first chunk (in chunk order)
  with a mismatch, where the merge stopped, else null;
* ``chunks``: ``{"size", "count", "merged"}`` (cases per chunk, chunks in the campaign,
  chunks merged here);
* ``tasks``: one row per task, in plan order: ``task`` (its name), ``cases``, ``mismatches``,
  ``failures`` (the first ``max_failures`` failing cases in case order, each with its
  ``chunk`` id and ``case`` number: ops ``a``, ``b``, ``got``, ``want`` as hex encodings,
  "nan" = any NaN; fixed ``operands``, ``got``, ``want`` raws and ``got_format``,
  ``want_format``; math ``x``, ``bits``, ``y``, ``reference``, ``ulp``, ``ulp_f64``), plus the
  kind's fields (``ops.merge_task``: op, format, mode, ftz, against, cycles, cycles_other,
  cycles_agree; ``fixed_ops.merge_task``: op, formats, to, mode, overflow, result_format;
  ``math_sweep.merge_task``: the precision report's row fields and not_faithful,
  histogram, worst, max_ulp_allowed, faithful_required);
* ``skipped``: ``{"task", "reason"}`` for what the plan left out (a mode without a
  reference, a seeded mode, a function without a reduced domain);
* ``first_failures``: the first ``max_failures`` failures over all tasks, with ``task``.
"""
from __future__ import annotations

import json
from pathlib import Path

SCHEMA = "fixedfloat.verify/1"


def document(spec, fingerprint, tasks, skipped, chunks, results, stopped_at, mod,
             total_chunks: int | None = None) -> dict:
    """Merge ``results`` (chunk id -> result) over ``chunks`` (in chunk order; of
    ``total_chunks``, all of them by default)."""
    total_chunks = len(chunks) if total_chunks is None else total_chunks
    by_task: dict[int, list] = {}
    for c in chunks:
        by_task.setdefault(c.task, []).append(c)
    rows, total, bad, cycles_ok = [], 0, 0, True
    for t, cs in sorted(by_task.items()):
        rs = [results[c.id] for c in cs]
        fails = [{"chunk": c.id, **f} for c, r in zip(cs, rs) for f in r["failures"]]
        row = {"task": tasks[t]["name"], "cases": sum(r["cases"] for r in rs),
               "mismatches": sum(r["mismatches"] for r in rs),
               "failures": fails[:spec["max_failures"]]}
        row.update(mod.merge_task(spec, tasks[t], rs))
        cycles_ok &= row.get("cycles_agree", True)
        total += row["cases"]
        bad += row["mismatches"]
        rows.append(row)
    first = [{"task": r["task"], **f} for r in rows for f in r["failures"]][:spec["max_failures"]]
    complete = stopped_at is None and len(chunks) == total_chunks
    return {"schema": SCHEMA, "kind": spec["kind"], "campaign": spec, "fingerprint": fingerprint,
            "cases": total, "mismatches": bad, "ok": bad == 0 and cycles_ok and complete,
            "complete": complete, "stopped_at": stopped_at,
            "chunks": {"size": spec["chunk_size"], "count": total_chunks, "merged": len(chunks)},
            "tasks": rows, "skipped": skipped, "first_failures": first}


def dumps(doc: dict) -> str:
    return json.dumps(doc, indent=1, sort_keys=True, allow_nan=False) + "\n"


def markdown(doc: dict) -> str:
    """A short summary: totals, a table of the tasks (failing ones first), skipped tasks."""
    c = doc["campaign"]
    lines = [f"# Verification campaign: {doc['kind']}", "",
             f"{doc['cases']} cases, **{doc['mismatches']} mismatches**, "
             f"{'ok' if doc['ok'] else 'NOT OK'}"
             + ("" if doc["complete"] else f" (incomplete: {doc['chunks']['merged']} of "
                f"{doc['chunks']['count']} chunks" + (f", stopped at chunk {doc['stopped_at']})"
                                                        if doc["stopped_at"] else ")")) + ".",
             f"Formats: {', '.join(c.get('formats', [])) or '-'}; chunks of {c['chunk_size']} cases, "
             f"fingerprint `{doc['fingerprint'][:12]}`.", ""]
    rows = sorted(doc["tasks"], key=lambda r: r["mismatches"] == 0)
    if doc["kind"] == "math":
        lines += ["| task | inputs | max ulp | mean ulp | max ulp vs f64 | not faithful | mismatches |",
                  "|---|---:|---:|---:|---:|---:|---:|"]
        for r in rows:
            lines.append(f"| {r['task']} | {r['cases']} | {r['max_ulp']} | {_g(r['mean_ulp'])} | "
                         f"{_g(r['max_ulp_f64'])} | {r['not_faithful']} | {r['mismatches']} |")
    else:
        extra = "cycles" if doc["kind"] == "ops" else "result format"
        lines += [f"| task | cases | mismatches | {extra} | first failure |", "|---|---:|---:|---|---|"]
        for r in rows:
            f = r["failures"][0] if r["failures"] else None
            what = "-" if f is None else ", ".join(f"{k}={v}" for k, v in f.items() if k != "case")
            val = r.get("cycles", "-") if doc["kind"] == "ops" else r.get("result_format") or "-"
            if r.get("cycles_agree") is False:
                val = f"**{r['cycles']} vs {r['cycles_other']}**"
            lines.append(f"| {r['task']} | {r['cases']} | {r['mismatches']} | {val} | {what} |")
    if doc["skipped"]:
        lines += ["", "Skipped:", ""] + [f"- {s['task']}: {s['reason']}" for s in doc["skipped"]]
    return "\n".join(lines) + "\n"


def _g(v):
    return v if isinstance(v, str) else f"{v:.4g}"


def write(path, doc: dict, timings: dict | None = None) -> None:
    """``path`` (JSON), the Markdown beside it (``.md``) and ``.timings.json``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dumps(doc))
    path.with_suffix(".md").write_text(markdown(doc))
    if timings is not None:
        path.with_suffix(".timings.json").write_text(json.dumps(timings, indent=1, sort_keys=True) + "\n")
