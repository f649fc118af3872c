"""Shared helpers for the back-end tests: corpus paths, case expectations and
an independent check that an allocation keeps every value intact.

Case files (tests/pfman/backend/cases/*.pf) state their expected results in
comments:
    // expect-live: NAME FIRST-LAST   one varying web of variable NAME, live from
                                      the line of its first definition to the
                                      line of its last program point
    // expect-phis: NAME ...          the variables that get phis (all regions)
    // expect-budget-error BYTES: FILE:LINE:COL needs N bytes; live A (n), ...
    // expect-default: NAME V...          parameter NAME's folded default, element by
                                      element as binary32 (``none``: not constant)
"""
from __future__ import annotations

import re
from pathlib import Path

from pfman.ir import Block, If, Loop, Op, Value, sub_blocks

HERE = Path(__file__).parent
CASES = sorted((HERE / "cases").glob("*.pf"))
CORPUS = sorted((HERE.parent.parent.parent / "pfman" / "corpus").glob("*.pf"))


def expectations(text: str) -> dict:
    out = {"live": [], "phis": None, "budget": None, "defaults": {}}
    for line in text.splitlines():
        m = re.match(r"\s*//\s*expect-live:\s*([\w.]+)\s+(\d+)-(\d+)\s*$", line)
        if m:
            out["live"].append((m.group(1), int(m.group(2)), int(m.group(3))))
        m = re.match(r"\s*//\s*expect-phis:\s*(.*)$", line)
        if m:
            out["phis"] = sorted(m.group(1).split())
        m = re.match(r"\s*//\s*expect-budget-error\s+(\d+):\s*(\S+)\s+needs (\d+) bytes; live (.*)$", line)
        if m:
            out["budget"] = (int(m.group(1)), m.group(2), int(m.group(3)),
                             [p.strip() for p in m.group(4).split(",")])
        m = re.match(r"\s*//\s*expect-default:\s*(\w+)\s+(.*)$", line)
        if m:
            words = m.group(2).split()
            out["defaults"][m.group(1)] = None if words == ["none"] else [float(w) for w in words]
    return out


class Clobbered(AssertionError):
    pass


def check_allocation_by_execution(compiled, loop_iterations: int = 2) -> int:
    """Walk the SSA program in stream order (both arms of every if, every loop
    body `loop_iterations` times), keeping for each pixel-memory byte the web
    that last wrote it; every read of a varying value must find all of its
    bytes still owned by its own web.  Call scratch clobbers its bytes at the
    call.  Independent of how liveness computed the intervals: it checks
    their consequence.  Returns the number of reads checked."""
    alloc = compiled.allocation
    lt = compiled.lifetimes
    owner: dict = {}
    checked = [0]
    fixed_ids = {id(f[1]) for f in alloc.fixed}

    def tracked(v) -> bool:
        return isinstance(v, Value) and not v.uniform and v.nbytes > 0 and v.kind in ("var", "temp")

    def read(v, where):
        if not tracked(v):
            return
        web = lt.web_of[id(v)]
        at = alloc.address[v]
        for b in range(at, at + v.nbytes):
            if owner.get(b) is not web:
                raise Clobbered(f"{v.name} at byte {b} was overwritten before {where}")
        checked[0] += 1

    def write(v):
        if not tracked(v):
            return
        web = lt.web_of[id(v)]
        at = alloc.address[v]
        assert at >= alloc.fixed_bytes, f"{v.name} placed in the fixed area"
        for b in range(at, at + v.nbytes):
            owner[b] = web

    def op(o: Op):
        if o.opcode != "phi":
            for a in o.args:
                read(a, f"{o.opcode} -> {o.result.name if o.result else '-'}")
        point = lt.op_point.get(id(o))
        if point in alloc.scratch:
            at, n = alloc.scratch[point]
            for b in range(at, at + n):
                owner[b] = "scratch"
        if o.result is not None and id(o.result) not in fixed_ids:
            write(o.result)

    def block(b: Block):
        for item in b.items:
            if isinstance(item, Op):
                op(item)
            elif isinstance(item, If):
                read(item.cond, "if")
                block(item.then)
                block(item.else_)
                for phi in item.phis:
                    for a in phi.args:
                        read(a, f"phi {phi.result.name}")
                    write(phi.result)
            else:
                for a in getattr(item, "args", []):
                    read(a, "region args")
                for phi in item.phis:
                    read(phi.args[0], f"phi {phi.result.name}")
                    write(phi.result)
                for _ in range(loop_iterations):
                    if isinstance(item, Loop):
                        block(item.cond_block)
                        read(item.cond, "loop condition")
                        block(item.body)
                        block(item.step)
                    else:
                        block(item.body)
                        for a in item.args:
                            read(a, "region args (next light)")
                    for phi in item.phis:
                        read(phi.args[1], f"phi {phi.result.name} (back edge)")
                        write(phi.result)
                if isinstance(item, Loop):
                    block(item.cond_block)
                    read(item.cond, "loop exit test")

    block(compiled.ssa.body)
    return checked[0]
