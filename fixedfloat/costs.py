"""The one table of PE micro-operation costs, and the clock.

Every cycle the library reports comes from this table: the microcode engine
charges these entries as it runs, and the fast engine charges the totals the
microcode produced (see ``fixedfloat.engine.dispatch``).  No other module writes a
cycle count.

The cost rule
-------------
A PixelFlow processing element (seed 5.1) has 256 bytes of pixel memory, an
8-bit ALU with integer multiply and an enable flag.  We model its memory as a
single-ported byte memory: **one cycle per byte read from or written to pixel
memory**, ALU work overlapped with the accesses, and **one cycle for an
instruction that touches no memory** (setting the carry flag, loading the
enable flag).  A byte the host writes into each PE for one operation (the
random plane of stochastic rounding, ``fixedfloat.rounding``) is one write.
Under that rule a byte add ``c = a + b`` is 2 reads + 1 write
= 3 cycles, and a 16-bit add is 2 * 3 + 1 (clear carry) = 7 cycles, which is
Table 2's 0.07 us at 100 MHz; the 32-bit add is then 4 * 3 + 1 = 13 cycles
(0.13 us).  The add rows are thus *explained* by the rule, not fitted.

The same rule predicts the divide rows: a non-restoring divider keeps the
partial remainder and the dividend/quotient in one shift register; each
quotient bit costs one ``divstep`` (read remainder byte, read divisor byte,
write: 3) per remainder byte and one ``shift1`` (read, write: 2) per dividend
byte, so an unsigned 16-bit divide's loop is 16 * (2*3 + 2*2) = 160 cycles
and a 32-bit one's 32 * (4*3 + 4*2) = 640 -- Table 2's 1.60 and 6.40 us.
The program around the loop costs what it does by the same rule, and the
library charges it: one more ``shift1`` pass to bring the last quotient bit
in (2 per dividend byte), one ``const`` (the zero the remainder starts from)
and two ``flag`` sets (the first step's subtract flag and shift-in bit):
16-bit 160 + 4 + 1 + 2 = 167, 32-bit 640 + 8 + 1 + 2 = 651 (1.04 and 1.02 of
the paper).

Calibrated constants (two, on Table 2's fixed-point rows only)
--------------------------------------------------------------
* ``mac``: one byte-by-byte multiply-accumulate step of a schoolbook
  multiply (4 memory accesses by the rule, plus the multiplier's latency).
  Calibrated on the 16-bit multiply row: that multiply is 4 partial products
  x ``mac`` + 2 row-carry ``store``s + 1 ``const`` (the zero byte that seeds
  the first row's accumulator and carry), and ``mac`` = 12 is the integer that
  puts it nearest Table 2's 50 (51, 1.02); the 32-bit row (16 * 12 + 4 + 1 =
  197 vs 200) is then a prediction.
* ``sqrt_setup``: a fixed per-operation cost of the square root, charged once
  by the fixed-point ``sqrt`` program.  The digit-recurrence loop (two
  radicand bits and one root bit per step, one ``divstep``-cost step per
  remainder byte, ``shift1`` per radicand and root byte) costs 96 cycles at 16
  bits and 336 at 32 bits (+2 for a const and a flag), against Table 2's 122
  and 333: the paper's rows grow 2.73x from 16 to 32 bits where every
  per-step variant we tried grows 3.1-3.5x (an extra remainder or root byte:
  122/386, 114/402; a restoring step with a masked write-back: 138/450; a
  4-access trial read: 114/386; one extra root bit: 124/385; skipping
  consumed radicand bytes makes both cheaper).  No integer cost added per
  step puts both rows within 10% (+1: 106/354, +2: 114/370), so the gap is
  a fixed cost; the paper does not say what it is (its +, * and / rows show
  no such overhead), so it is calibrated: 16 cycles, the value
  that minimises the larger relative error of the two sqrt rows (114 vs
  122: 0.93; 354 vs 333: 1.06).

Everything else -- the 32-bit +, * and / rows, the float32 column, math
functions, shaders -- is a prediction of this table.
"""

from __future__ import annotations

#: PE clock.  The paper does not state it; 100 MHz is the working assumption (the
#: README's "fixedfloat: the processing element"): with the cost rule above it makes
#: Table 2's 16-bit add exactly 7 cycles.
CLOCK_HZ = 100_000_000

#: Cycles per micro-operation.  Key: micro-op name used by ``fixedfloat.alu``.
MICRO_OP_CYCLES: dict[str, int] = {
    # -- by the memory-access rule (1 cycle per byte read or written) --------
    "const": 1,      # write an immediate byte: 1 write
    "move": 2,       # copy a byte: 1 read + 1 write
    "add": 3,        # a + b + carry -> byte, carry flag: 2 reads + 1 write
    "sub": 3,        # a - b - borrow -> byte, borrow flag: 2 reads + 1 write
    "logic": 3,      # and / or / xor of two bytes: 2 reads + 1 write
    "not": 2,        # complement: 1 read + 1 write
    "funnel": 3,     # (hi:lo) >> k for a constant k: 2 reads + 1 write
    "sign": 2,       # 0xFF if bit 7 else 0x00 (arithmetic shift by 7): 1 read + 1 write
    "compare": 2,    # a - b - borrow, flag only, no result written: 2 reads
    "select": 3,     # flag ? a : b, an enable-masked move: 2 reads + 1 write
    "mul": 4,        # 8x8 -> 16 product, two bytes out: 2 reads + 2 writes
    "shift1": 2,     # shift a byte by 1..7 bits through the carry: 1 read + 1 write
    "divstep": 3,    # shift-in + add/subtract one remainder byte: 2 reads + 1 write
    "store": 1,      # write a byte held in the ALU (a multiply row's carry): 1 write
    "flag": 1,       # set/clear the carry flag, or load the enable flag: no memory
    "random": 1,     # the host writes this op's random byte into each PE (stochastic
                     # rounding, fixedfloat.rounding): 1 write
    # -- placeholder (neither the rule nor the paper gives it) ---------------
    "texture": 100,  # one texture-memory lookup per PE, issued by sim.isa.TextureLookup;
                     # uncalibrated placeholder: the paper gives no lookup time
    # -- calibrated (see module docstring) ---------------------------------
    "mac": 12,       # acc + a*b + carry -> byte, carry; calibrated: 16-bit multiply ~ 50
    "sqrt_setup": 16,  # fixed cost of one fixed-point sqrt; calibrated on both sqrt rows
}

#: The constants fitted to the paper (the rest follow the memory-access rule).
CALIBRATED = ("mac", "sqrt_setup")


def cycles_to_us(cycles: float, clock_hz: float = CLOCK_HZ) -> float:
    """Microseconds taken by ``cycles`` PE cycles at ``clock_hz``."""
    return cycles * 1e6 / clock_hz
