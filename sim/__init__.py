"""sim: the PixelFlow SIMD array -- a region of PEs running instruction streams.

    from sim import Region, run, isa
    r = Region(8, 4)                                  # 32 PEs, 256 bytes each
    r.store(0, Fixed.from_float(xs, F16), masked=False)
    res = run([isa.FixedUnary("abs", 2, 0, F16)], r)  # cycles from fixedfloat.costs
    res.total, res.us, r.load(2, ...)

Modules: ``sim.memory`` (Region: pixel memory, enable flags, host and
texture memory), ``sim.isa`` (the instruction set), ``sim.execute`` (run a
stream, count cycles), ``sim.vector`` (vector builtins and light models as
Float compositions), ``sim.mathcalls`` (the mathlib functions a stream calls
by name), ``sim.externals`` (Python callables linked by name).

The machine around the array (import them by name; ``sim`` does not load
them): ``sim.gl`` (the OpenGL-style API), ``sim.raster``,
``sim.rendering_node``, ``sim.compose``, ``sim.shading_node``,
``sim.framebuffer``.
"""

from . import externals, isa
from .execute import LoopLimitError, StreamResult, check, register, run
from . import maps, neighbours  # noqa: F401,E402 (register their executors)
from .maps import EnvironmentMap, ShadowMap
from .mathcalls import MathFunctionError
from .externals import ExternalNameError
from .isa import (BoolLogic, CompareTo, ConeTest, EnableAnd, LightModel, VectorCall)
from .isa import FixedMathCall, IndexedLoad, IndexedStore
from .isa import (Broadcast, Cast, Compare, EnableElse, EnablePop, EnablePush, ExternalCall,
                  FixedBinary, FixedToFloat, FixedUnary, FloatBinary, FloatCompare, FloatConvert,
                  FloatToFixed, FloatUnary, Instruction, MathCall, Move, Stream, TextureLookup,
                  WhileAny)
from .memory import (EnableStackError, HostNameError, MemoryRangeError, Region,
                     TextureNameError)

__all__ = [
    "externals", "isa", "StreamResult", "check", "register", "run",
    "LoopLimitError", "MathFunctionError", "ExternalNameError",
    "Broadcast", "Cast", "Compare", "EnableElse", "EnablePop", "EnablePush", "ExternalCall",
    "FixedBinary", "FixedToFloat", "FixedUnary", "FloatBinary", "FloatCompare", "FloatConvert",
    "FloatToFixed", "FloatUnary", "Instruction", "MathCall", "Move", "Stream", "TextureLookup",
    "WhileAny", "BoolLogic", "CompareTo", "ConeTest", "EnableAnd", "LightModel", "VectorCall",
    "FixedMathCall", "IndexedLoad", "IndexedStore",
    "EnableStackError", "HostNameError", "MemoryRangeError", "Region", "TextureNameError",
    "EnvironmentMap", "ShadowMap", "maps", "neighbours",
]
