"""The microcode floating-point engine: IEEE-754 on the PE's 8-bit ALU.

Every operation takes and returns 1-D ``uint64`` arrays of encodings (loading
them into byte planes is the host's job and costs nothing) and computes with
``fixedfloat.alu`` micro-ops and the ``fixedfloat.words`` chains built from
them only, so its cycles come from the cost table.  No Python control flow
depends on lane values: every lane runs every step, conditions are flags
feeding enable-masked writes or selects.  Results equal ``float_fast`` bit for
bit (tests check it).

One program family per module:

* ``byte_ops`` -- add, sub, mul, div, sqrt written the SIMD way on the layout
  of ``byte_layout`` (whole significand bytes over one guard byte): binary32,
  bfloat16, binary16 and the other formats with p % 8 == 0 or p <= 24 and few
  exponent bits.
* ``raw_ftz`` -- the flush-to-zero multiply with a raw exponent word
  (binary32, bfloat16, binary16, ...).
* ``generic`` -- any precision and exponent width (binary64, ...), and every
  conversion between float formats.
* ``misc`` -- layout-free ops: neg, abs, compare, min/max, rint.
* ``fixed_convert`` -- Float <-> Fixed conversions, ldexp, frexp (the
  microcode of ``fixedfloat.float_convert``).

``programs.PROGRAMS`` is the one table that says which program runs for which
operation and format; ``common`` holds what several families share.
Multi-byte chains use the fused forms in ``words`` (one call = ``len(word)``
byte micro-ops, same cycles) to keep Python overhead down.
"""

from .misc import abs_, compare, minmax, neg, rint
from .programs import PROGRAMS, add, convert, div, mul, program, sqrt, sub

__all__ = ["add", "sub", "mul", "div", "sqrt", "convert", "neg", "abs_", "compare", "minmax", "rint",
           "PROGRAMS", "program"]
