"""fixedfloat: numbers as they live on a PixelFlow processing element.

``fixed<size,exponent>`` (``FixedFormat``, ``Fixed``) and emulated IEEE
floating point, every operation built from 8-bit ALU micro-operations
(``fixedfloat.alu``) whose cycles come from one table (``fixedfloat.costs``).
Two engines give identical bits and identical cycles: ``"microcode"`` (the
byte-level reference) and ``"fast"`` (word-level numpy, the default).

One public name per operation (``fixedfloat.ops``): ``ff.sqrt``, ``ff.add``,
``ff.minimum``, ``ff.floor``, ... take a ``Fixed`` or a ``Float``.  Both
classes are numpy-like arrays (``fixedfloat.hostarray``: shapes, indexing,
``np.asarray``) and numpy's ufuncs run their emulated operations
(``fixedfloat.array_protocol``).

    import fixedfloat as ff
    f = ff.FixedFormat(16, 8)
    x = ff.Fixed.from_float([1.5, -2.25], f)
    with ff.count_cycles() as c, ff.engine("microcode"):
        y = ff.add(x, x, out=f)
    c.cycles, c.by_op
"""

from .costs import CLOCK_HZ, MICRO_OP_CYCLES, cycles_to_us
from .cycles import CycleCounter, count_cycles
from .engine import ENGINES, current_engine, engine, set_engine
from .fixed import Fixed, cast, shift
from .fixed_format import FixedFormat
from .floating import BFLOAT16, FLOAT16, FLOAT32, FLOAT64, Float, FloatFormat, flush_to_zero
from .float_convert import frexp, from_fixed, ldexp, to_fixed
from .hostarray import broadcast_to, concatenate, stack
from .ops import (absolute, add, ceil, div, floor, maximum, minimum, mod, mul, neg, rint, sqrt,
                  sub, trunc)
from .where import where
from .flags import flag_and, flag_not, flag_or, flag_xor
from .rounding import OVERFLOW_MODES, ROUNDING_MODES, SEEDED_MODES, current_rounding, rounding

__all__ = [
    "CLOCK_HZ", "MICRO_OP_CYCLES", "cycles_to_us", "CycleCounter", "count_cycles",
    "ENGINES", "current_engine", "engine", "set_engine",
    "Fixed", "FixedFormat", "cast", "shift",
    "Float", "FloatFormat", "FLOAT16", "BFLOAT16", "FLOAT32", "FLOAT64", "flush_to_zero",
    "absolute", "add", "ceil", "div", "floor", "maximum", "minimum", "mod", "mul", "neg", "rint",
    "sqrt", "sub", "trunc", "broadcast_to", "concatenate", "stack",
    "OVERFLOW_MODES", "ROUNDING_MODES", "SEEDED_MODES", "current_rounding", "rounding",
    "where", "flag_and", "flag_or", "flag_not", "flag_xor", "ldexp", "frexp", "to_fixed", "from_fixed",
]
