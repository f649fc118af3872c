"""sim: the PixelFlow SIMD array -- a region of PEs running instruction streams.

    from sim import Region, run, isa
    r = Region(8, 4)                                  # 32 PEs, 256 bytes each
    r.store(0, Fixed.from_float(xs, F16), masked=False)
    res = run([isa.FixedUnary("abs", 2, 0, F16)], r)  # cycles from fixedfloat.costs
    res.total, res.us, r.load(2, ...)

Modules: ``sim.memory`` (Region: pixel memory, enable flags, host and
texture memory), ``sim.isa`` (the instruction set), ``sim.execute`` (run a
stream, count cycles).
"""

from . import isa
from .execute import StreamResult, check, register, run
from .isa import (Broadcast, Cast, Compare, EnableElse, EnablePop, EnablePush, FixedBinary,
                  FixedUnary, Instruction, Move, Stream, TextureLookup)
from .memory import (EnableStackError, HostNameError, MemoryRangeError, Region,
                     TextureNameError)

__all__ = [
    "isa", "StreamResult", "check", "register", "run",
    "Broadcast", "Cast", "Compare", "EnableElse", "EnablePop", "EnablePush", "FixedBinary",
    "FixedUnary", "Instruction", "Move", "Stream", "TextureLookup",
    "EnableStackError", "HostNameError", "MemoryRangeError", "Region", "TextureNameError",
]
