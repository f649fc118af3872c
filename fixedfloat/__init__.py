"""fixedfloat: numbers as they live on a PixelFlow processing element.

``fixed<size,exponent>`` (``FixedFormat``, ``Fixed``) and emulated IEEE
floating point, every operation built from 8-bit ALU micro-operations
(``fixedfloat.alu``) whose cycles come from one table (``fixedfloat.costs``).
Two engines give identical bits and identical cycles: ``"microcode"`` (the
byte-level reference) and ``"fast"`` (word-level numpy, the default).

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
from .fixed import (Fixed, absolute, add, cast, div, maximum, minimum, mod, mul, neg, shift,
                    sqrt, sub)
from .fixed_format import FixedFormat
from .floating import (BFLOAT16, FLOAT16, FLOAT32, FLOAT64, Float, FloatFormat, ceil, floor,
                       flush_to_zero, fsqrt, rint, trunc)
from .float_convert import frexp, from_fixed, ldexp, to_fixed
from .where import where
from .flags import flag_and, flag_not, flag_or, flag_xor
from .rounding import OVERFLOW_MODES, ROUNDING_MODES, current_rounding, rounding

__all__ = [
    "CLOCK_HZ", "MICRO_OP_CYCLES", "cycles_to_us", "CycleCounter", "count_cycles",
    "ENGINES", "current_engine", "engine", "set_engine",
    "Fixed", "FixedFormat", "absolute", "add", "cast", "div", "maximum", "minimum", "mod",
    "mul", "neg", "shift", "sqrt", "sub",
    "Float", "FloatFormat", "FLOAT16", "BFLOAT16", "FLOAT32", "FLOAT64", "flush_to_zero",
    "fsqrt", "floor", "ceil", "trunc", "rint",
    "OVERFLOW_MODES", "ROUNDING_MODES", "current_rounding", "rounding",
    "where", "flag_and", "flag_or", "flag_not", "flag_xor", "ldexp", "frexp", "to_fixed", "from_fixed",
]
