"""Scratch memory of varying calls: the bytes a call needs beyond its operands.

Contract: ``call_scratch_bytes(callee) -> int`` (an estimate, see the table)
and ``op_scratch_bytes(op) -> int`` for an IR op (0 unless it is a varying
call of a mathlib function, builtin or light model; ``attrs["scratch_as"]``,
when present, names the table entry instead of the callee).  ``pfman.liveness``
records the need at the call's point; ``pfman.allocate`` reserves it there.
"""
from __future__ import annotations

#: Scratch bytes a varying call needs beyond its arguments and result.  An
#: ESTIMATE (the simulator does not materialise these temporaries; the
#: compiler reserves them): the number of binary32 temporaries (4 bytes
#: each) the PE evaluation keeps live at once -- range reduction plus a
#: Horner accumulator for the polynomial functions (seed 6.1.4), two lattice
#: corners and gradients for noise.  The light models are counted on the
#: evaluation order of sim.vector.light_model, componentwise updates in
#: place, the arguments, L and Cl read where they are:
#:   diffuse  Ln = normalize(L) (3) + its length (1); d = Ln.N keeps Ln + d;
#:            max(d, 0) in place: peak 4;
#:   specular Ln + length (4); H = Ln + V over Ln, normalised: H, d, length
#:            (5); e = 1/roughness: H, d, e (5); x = max(N.H, 0) and
#:            pow(x, e) with pow's 4: d, x, e + 4 = peak 7;
#:   phong    Ln + d (4) while normalize(V) (3) + length (1): 8; reflect in
#:            place needs N.V (1): Ln, d, R, N.V = 8; then d, x + pow's 4 = 6:
#:            peak 8.
_SCRATCH_FLOATS = {
    "sin": 3, "cos": 3, "tan": 4, "asin": 3, "acos": 3, "atan": 3, "atan2": 4,
    "exp": 3, "exp2": 3, "log": 3, "log2": 3, "pow": 4, "sqrt": 2, "noise": 8,
    "normalize": 3, "length": 3, "distance": 4, "faceforward": 1, "reflect": 1,
    "smoothstep": 2, "mix": 1, "step": 0, "clamp": 0, "min": 0, "max": 0, "abs": 0,
    "sign": 0, "floor": 1, "ceil": 1, "mod": 1, "radians": 0, "degrees": 0,
    "transform": 5, "vtransform": 5, "ntransform": 5, "texture": 0,
    "xcomp": 0, "ycomp": 0, "zcomp": 0, "comp": 0,
    "ambient": 0, "diffuse": 4, "specular": 7, "phong": 8,
    # pfman.codegen_maps / sim.maps: a transform's three sums, a product and w
    # (above); a blurred texture's shifted s and t, the sum and a tap; an
    # environment lookup's direction (3), atan2's (4) and the tap sum's... (8);
    # a shadow lookup's x, y, z, w, s, t, depth, the count and a tap (9);
    # random numbers and derivatives write their results only
    "texture_blur": 4, "environment": 8, "shadow": 9, "random": 0, "Du": 0, "Dv": 0,
    "cellnoise": 6,
}
_FLOAT_BYTES = 4


def call_scratch_bytes(callee: str) -> int:
    """Estimated scratch bytes for one varying call of `callee` (see
    _SCRATCH_FLOATS); 16 bytes for a name not in the table (externals run on
    the host and need none: callers pass kind "extern" to op_scratch_bytes)."""
    return _SCRATCH_FLOATS.get(callee, 4) * _FLOAT_BYTES


def op_scratch_bytes(op) -> int:
    """Scratch bytes for a `call` op (0 for uniform calls, externals and other ops)."""
    if op.opcode != "call" or op.uniform or op.attrs.get("callee_kind") == "extern":
        return 0
    return call_scratch_bytes(op.attrs.get("scratch_as", op.attrs.get("callee", "")))
