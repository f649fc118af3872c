"""A region of the PixelFlow SIMD array: pixel memory, enable flags, host memory.

A PixelFlow node's SIMD array is 128 x 64 processing elements (PEs), each with
256 bytes of pixel memory, an 8-bit ALU and an enable flag (seed 5.1).  A
``Region`` models one such array (any ``width x height`` for tests):

* ``region.mem`` -- pixel memory, a ``uint8`` array of shape
  ``(memory_bytes, lanes)``: row = byte address, column = lane (PE).  Lane
  ``i`` is the pixel ``(x, y) = (i % width, i // width)``.
* ``region.enable`` -- one 0/1 ``uint8`` flag per lane; ``region.enable_stack``
  -- the saved enable sets of the enclosing SIMD conditionals (seed 6.1.4).
* ``region.host`` -- microprocessor memory: ``name -> value`` for uniforms
  (seed 6.3.1: uniform values live in main memory, not pixel memory).
* ``region.textures`` -- texture memory: ``name -> 2-D image`` (numpy array
  of numbers, or a 2-D ``Fixed``), indexed ``[t_row, s_column]``.

A fixed-point value of format ``fmt`` at byte address ``addr`` occupies
``fmt.nbytes`` bytes, little-endian two's complement (the unused top bits of
the last byte hold the sign / zero extension).  ``load`` and ``store`` are the
host's view of memory and charge no PE cycles; the executor (``sim.execute``)
charges the instructions that use them.  ``store`` writes only the enabled
lanes (masked write), which is how SIMD conditionals take effect.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from fixedfloat import Fixed, FixedFormat
from fixedfloat.byteplanes import from_planes, to_planes

DEFAULT_WIDTH = 128
DEFAULT_HEIGHT = 64
DEFAULT_MEMORY_BYTES = 256


class MemoryRangeError(IndexError):
    """An access outside pixel memory (message: address, size, memory size)."""


class HostNameError(KeyError):
    """A host (microprocessor) memory name that is not defined."""

    def __str__(self) -> str:          # KeyError would repr() the message
        return str(self.args[0]) if self.args else ""


class TextureNameError(KeyError):
    """A texture name that is not in texture memory."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


class EnableStackError(RuntimeError):
    """An ``else``/``pop`` with no enclosing ``push``."""


class Region:
    """``width x height`` PEs with ``memory_bytes`` bytes of pixel memory each.

    All memory starts zero, every PE enabled, the enable stack empty, host
    and texture memory empty (plain dicts: assign to them freely)."""

    def __init__(self, width: int = DEFAULT_WIDTH, height: int = DEFAULT_HEIGHT,
                 memory_bytes: int = DEFAULT_MEMORY_BYTES,
                 host: dict[str, Any] | None = None,
                 textures: dict[str, Any] | None = None):
        for name, v in (("width", width), ("height", height), ("memory_bytes", memory_bytes)):
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                raise ValueError(f"{name} must be a positive integer, got {v!r}")
        self.width = int(width)
        self.height = int(height)
        self.memory_bytes = int(memory_bytes)
        self.mem = np.zeros((self.memory_bytes, self.lanes), dtype=np.uint8)
        self.enable = np.ones(self.lanes, dtype=np.uint8)
        self.enable_stack: list[np.ndarray] = []
        self.host: dict[str, Any] = dict(host or {})
        self.textures: dict[str, Any] = dict(textures or {})

    # ------------------------------------------------------------ geometry
    @property
    def lanes(self) -> int:
        """Number of PEs (``width * height``)."""
        return self.width * self.height

    def pixel_xy(self) -> tuple[np.ndarray, np.ndarray]:
        """``(x, y)`` integer coordinates of every lane."""
        i = np.arange(self.lanes)
        return i % self.width, i // self.width

    def as_image(self, values) -> np.ndarray:
        """Per-lane ``values`` (length ``lanes``) reshaped to ``(height, width)``."""
        return np.asarray(values).reshape(self.height, self.width)

    @property
    def enabled(self) -> np.ndarray:
        """The enable flags as a bool array."""
        return self.enable.astype(bool)

    # ------------------------------------------------------------ memory
    def check_range(self, addr: int, nbytes: int) -> None:
        """Raise ``MemoryRangeError`` unless bytes ``[addr, addr+nbytes)`` exist."""
        if isinstance(addr, bool) or not isinstance(addr, (int, np.integer)):
            raise TypeError(f"byte address must be an integer, got {addr!r}")
        addr, nbytes = int(addr), int(nbytes)
        if addr < 0 or nbytes < 0 or addr + nbytes > self.memory_bytes:
            raise MemoryRangeError(
                f"pixel memory access at address {addr} of {nbytes} byte(s) is out of range: "
                f"memory has {self.memory_bytes} bytes (valid addresses 0..{self.memory_bytes - 1})")

    def planes(self, addr: int, nbytes: int) -> list[np.ndarray]:
        """Copies of the byte planes ``addr .. addr+nbytes-1`` (least significant first)."""
        self.check_range(addr, nbytes)
        return [self.mem[addr + i].copy() for i in range(nbytes)]

    def write_planes(self, addr: int, planes: list[np.ndarray], masked: bool = True) -> None:
        """Write byte planes at ``addr``; with ``masked`` only enabled lanes change."""
        self.check_range(addr, len(planes))
        en = self.enabled
        for i, p in enumerate(planes):
            p = np.broadcast_to(np.asarray(p, dtype=np.uint8), (self.lanes,))
            if masked:
                np.copyto(self.mem[addr + i], p, where=en)
            else:
                self.mem[addr + i] = p

    def load(self, addr: int, fmt: FixedFormat) -> Fixed:
        """The ``fmt`` value of every lane at ``addr`` (a 1-D ``Fixed`` of ``lanes``).

        Only the low ``fmt.size`` bits are significant; they are sign- (or
        zero-) extended, so any byte contents load without error."""
        if not isinstance(fmt, FixedFormat):
            raise TypeError(f"fmt must be a FixedFormat, got {type(fmt).__name__}")
        raw = from_planes(self.planes(addr, fmt.nbytes), fmt.signed)
        if fmt.size < 64:
            raw = raw.astype(np.int64) & ((1 << fmt.size) - 1)
            if fmt.signed:
                raw = np.where(raw >= (1 << (fmt.size - 1)), raw - (1 << fmt.size), raw)
        return Fixed.from_raw(raw, fmt)

    def store(self, addr: int, value: Fixed, masked: bool = True) -> None:
        """Write ``value`` (a ``Fixed``: scalar or one per lane) at ``addr`` in
        its own format's ``nbytes`` bytes.  Only enabled lanes are written
        unless ``masked=False`` (a host load of pixel memory)."""
        if not isinstance(value, Fixed):
            raise TypeError(f"store takes a Fixed value, got {type(value).__name__}; "
                            f"convert with Fixed.from_float(x, fmt)")
        raw = np.asarray(value.raw)
        if raw.size not in (1, self.lanes):
            raise ValueError(f"store of {raw.size} values into a region of {self.lanes} lanes")
        raw = np.broadcast_to(raw.reshape(-1), (self.lanes,))
        self.write_planes(addr, to_planes(raw, value.fmt.nbytes), masked=masked)

    # ------------------------------------------------------------ host / textures
    def host_value(self, name: str) -> Any:
        """The uniform ``name`` from host memory (``HostNameError`` if absent)."""
        try:
            return self.host[name]
        except KeyError:
            known = ", ".join(sorted(self.host)) or "none"
            raise HostNameError(f"unknown host (uniform) name {name!r}; defined: {known}") from None

    def texture(self, name: str) -> Any:
        """The image ``name`` from texture memory (``TextureNameError`` if absent)."""
        try:
            return self.textures[name]
        except KeyError:
            known = ", ".join(sorted(self.textures)) or "none"
            raise TextureNameError(f"unknown texture {name!r}; defined: {known}") from None

    def __repr__(self) -> str:
        return (f"Region({self.width}x{self.height}, {self.memory_bytes} bytes/PE, "
                f"{int(self.enable.sum())}/{self.lanes} enabled, stack depth {len(self.enable_stack)})")
