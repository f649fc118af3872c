"""Fusing light loops: one IR-to-IR pass after lowering (pfman.lower).

Contract: ``fuse_light_loops(body)`` rewrites a lowered shader body in place.
Each shading-model call (ambient, diffuse, specular, phong) lowers to its own
implicit ``Illuminance`` region; merging the later top-level ones into the
first gives a surface one illum stream where possible, so each light runs
once (seed 6.1.5.1).  Program meaning is unchanged: the ops moved are pure
and read the same values.
"""
from __future__ import annotations

from .ir import Block, Illuminance, Op, Value, sub_blocks, walk_ops


def _defined(items) -> set:
    out = set()
    for item in items:
        if isinstance(item, Op):
            if item.result is not None:
                out.add(id(item.result))
        else:
            for sub in sub_blocks(item):
                out |= _defined(sub.items)
    return out


def _external_reads(region) -> list:
    inside = _defined([region])
    reads = [a for a in region.args if isinstance(a, Value)]
    for op in walk_ops(Block([region])):
        reads += [a for a in op.args if isinstance(a, Value) and id(a) not in inside]
    return reads


def fuse_light_loops(body: Block) -> None:
    """Merge each later top-level implicit light loop R into the first top-level
    light loop F, when F is itself implicit (implicit loops run over all lights;
    each light call applies its own model's cone test).  The top-level ops
    between F and R that R needs (its arguments' conversions, broadcasts...)
    move before F with R's accumulator zeroing, provided what they read is
    computed before F; otherwise R stays a separate light loop.  Program
    meaning is unchanged: the moved ops are pure and read the same values."""
    items = body.items
    first = next((i for i, it in enumerate(items) if isinstance(it, Illuminance)), None)
    if first is None or not items[first].implicit or items[first].args:
        return
    i = first + 1
    while i < len(items):
        region = items[i]
        if isinstance(region, Illuminance) and region.implicit \
                and getattr(region, "init", None) is not None and items[i - 1] is region.init:
            moved = _movable(items, first, i - 1, _external_reads(region), region.init.result)
            if moved is not None:
                target = items[first]
                lifted = [items[k] for k in moved] + [region.init]
                for k in sorted(moved + [i - 1, i], reverse=True):
                    items.pop(k)
                items[first:first] = lifted
                first += len(lifted)
                target.body.items.extend(region.body.items)
                target.implicit = tuple(target.implicit) + tuple(region.implicit)
                i = first + 1
                continue
        i += 1


def _movable(items, first, stop, reads, own):
    """Indexes (ascending) of the top-level ops in items[first+1:stop] that must
    move before items[first] so that every value in `reads` is computed there;
    None if some needed value is defined inside a region or by a non-movable op."""
    region_defs = _defined([items[first]])
    for item in items[first + 1:stop]:
        if not isinstance(item, Op):
            region_defs |= _defined([item])
    producer = {}
    for k in range(first + 1, stop):
        item = items[k]
        if isinstance(item, Op) and item.result is not None:
            producer.setdefault(id(item.result), []).append(k)
    needed: set = set()
    work = [r for r in reads if r is not own]
    while work:
        value = work.pop()
        if id(value) in region_defs:
            return None
        ks = producer.get(id(value))
        if not ks:
            continue
        if len(ks) > 1 or value.kind != "temp":
            return None
        k = ks[0]
        if k in needed:
            continue
        needed.add(k)
        work += [a for a in items[k].args if isinstance(a, Value)]
    return sorted(needed)
