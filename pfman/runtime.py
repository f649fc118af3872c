"""Running compiled shaders on a region of the SIMD array.

    surface = Shader(pfman.compile_file("brick.pf"))
    light = Shader(pfman.compile_file("pointlight.pf"))
    result = surface.run(region, {"Ka": 1}, lights=[(light, {"from": (1, 2, -1)})],
                         inputs={"s": s, "t": t, "N": N, ...})
    result.total, result.us, result.outputs["Ci"]

Contract
--------
* ``Shader(compiled, variant="exact")``: a compiled surface or light
  (``pfman.compile_*``); ``variant`` "fast" uses mathlib's fast variants.
  ``streams(uniforms, ambient=False, base=0, ps_addr=None)`` returns the
  generated instruction streams; they are cached and regenerated only when a
  uniform parameter value (or the placement) changes (seed 6.1.6).
  ``generations`` counts the regenerations.
* ``run(region, uniforms, lights, inputs)`` shades one region:

  1. the host loads ``inputs`` (standard globals and varying parameters,
     name -> per-lane numbers) into the surface's fixed area; missing
     varying parameters get their constant default.  Like the transfer map
     of seed 6.2.1 this costs no PE cycles;
  2. runs pre-illum; for each illum stream, for each light: the host loads
     the surface position ``P`` into the light's ``Ps`` slot, the light
     stream runs in the memory above the surface's retained high-water mark
     at that illuminance (seed 6.1.5.1), its ``Cl`` is moved into the
     surface's ``Cl`` and ``L = -light L`` (surface-to-light) is written by
     three float negations -- the communication area; then the illum stream
     runs; then post-illum;
  3. returns a ``RunResult``: per-stream cycles, total, microseconds at the
     clock, and ``outputs`` (what the shader writes: Ci, Oi, output
     parameters, read back from the fixed area).

  Explicit ``illuminance`` streams skip ambient lights (RenderMan); each
  light is run once per illum stream that uses it (the cross-surface sharing
  of Figure 9 is the machine issue's job).  A light that does not fit above
  the high-water mark raises ``MemoryError`` naming the bytes.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import fixedfloat as ff
from fixedfloat import Fixed, Float
from fixedfloat.costs import CLOCK_HZ, cycles_to_us
from sim import Region, isa, run as sim_run

from . import codegen, stages
from .ir import Block, Const, Illuminate, sub_blocks, walk_ops
from .environment import DEFAULT as DEFAULT_ENVIRONMENT
from .pipeline import compile_file
from .symbols import FUNCTION_GLOBALS

PS_BYTES = 12          # the surface position handed to the lights (3 x binary32)


def _freeze(x):
    if isinstance(x, dict):
        return tuple(sorted((k, _freeze(v)) for k, v in x.items()))
    if isinstance(x, (list, tuple, np.ndarray)):
        return tuple(_freeze(v) for v in np.asarray(x, dtype=object).reshape(-1))
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    return x


def is_ambient_light(shader) -> bool:
    """A light with no ``illuminate``/``solar`` is ambient (RenderMan)."""
    def has(block):
        for item in block.items:
            if isinstance(item, Illuminate):
                return True
            if not hasattr(item, "opcode"):
                if any(has(b) for b in sub_blocks(item)):
                    return True
        return False
    return not has(shader.body)


@dataclass
class RunResult:
    """Cycles of one region: ``parts`` = [(label, cycles)], ``total``, ``us``,
    ``outputs`` (name -> per-lane numpy values)."""

    parts: list = field(default_factory=list)
    outputs: dict = field(default_factory=dict)

    @property
    def total(self) -> int:
        return sum(c for _, c in self.parts)

    @property
    def us(self) -> float:
        return cycles_to_us(self.total, CLOCK_HZ)


class Shader:
    """A compiled shader ready to run (see module doc)."""

    def __init__(self, compiled, variant: str = "exact"):
        self.compiled = compiled
        self.variant = variant
        self.ir, self.allocation = codegen.parts(compiled)
        self.name, self.kind = self.ir.name, self.ir.kind
        self.ambient = self.kind == "light" and is_ambient_light(self.ir)
        self._generators: dict = {}
        self._cache: dict = {}
        self._key = None
        self._checked: set = set()         # (id(cached stream), region signature) checked
        self.generations = 0

    # ------------------------------------------------------------ streams
    def streams(self, uniforms=None, ambient: bool = False, base: int = 0,
                ps_addr: int | None = None, fixed_at: dict | None = None, env=None) -> list:
        """The cached ``[(name, [Instruction])]`` for these uniform values in
        the frame ``env`` (pfman.environment; None: the default frame).
        ``base``, ``ps_addr`` and ``fixed_at`` place a light (pfman.codegen)."""
        values = codegen.uniform_values(self.compiled, uniforms)
        key = (_freeze(values), env)
        if key != self._key:               # a uniform parameter changed: regenerate
            self._cache.clear()
            self._checked.clear()
            self._key = key
        where = (base, ps_addr, _freeze(fixed_at or {}))
        place = (bool(ambient),) + where
        if place not in self._cache:
            gen = self._generators.get(where)
            if gen is None:
                l_addr = (fixed_at or {}).get("L")
                gen = codegen.load_generator(self.compiled, base, ps_addr, l_addr, fixed_at,
                                             self.variant)
                self._generators[where] = gen
            self._cache[place] = gen(values, bool(ambient), env)
            self.generations += 1
        return self._cache[place]

    def run_stream(self, part, region):
        """``sim.run`` of one of this shader's cached streams; the stream is
        checked (``sim.execute.check``) once per region size, host and
        texture names while it stays cached."""
        sig = (id(part), region.memory_bytes, region.lanes, tuple(sorted(region.host)),
               tuple(sorted(region.textures)))
        if sig in self._checked:
            return sim_run(part, region, checked=True)
        result = sim_run(part, region)
        self._checked.add(sig)
        return result

    # ------------------------------------------------------------ memory
    def fixed_address(self, name: str):
        """(address, Value) of the fixed-area global or parameter ``name``, or None."""
        for fname, v, at, _ in self.allocation.fixed:
            if fname == name:
                return at, v
        return None

    def high_water(self, region_item) -> int:
        """Bytes the surface keeps at the start of ``region_item`` (an
        Illuminance): the fixed area and every web live into it."""
        lt = self.allocation.lifetimes
        points = [lt.op_point[id(op)] for op in walk_ops(Block([region_item]))
                  if id(op) in lt.op_point]
        top = self.allocation.fixed_bytes
        if not points:
            return top
        p0 = min(points)
        for w, addr in self.allocation.web_address.items():
            if w.start < p0 <= w.end or (w.start <= p0 <= w.end and w.start == p0):
                top = max(top, addr + w.nbytes)
        return top

    # ------------------------------------------------------------ running
    def load_inputs(self, region, inputs: dict | None, uniforms=None) -> None:
        inputs = dict(inputs or {})
        for fname, v, at, nbytes in self.allocation.fixed:
            data = inputs.pop(fname, None)
            if data is None:
                param = next((p for p in self.ir.params if p.value is v), None)
                if param is not None and uniforms and fname in uniforms:
                    data = uniforms[fname]
                elif param is not None and isinstance(param.default, Const):
                    data = param.default.value
                else:
                    continue              # an output, or L/Cl: written by the streams
            store_value(region, at, v.type, data)
        for name in list(inputs):        # standard globals this shader does not read
            if name in FUNCTION_GLOBALS:
                inputs.pop(name)
        if inputs:
            raise KeyError(f"{self.name} has no varying input {', '.join(sorted(inputs))}; it "
                           f"reads: {', '.join(f[0] for f in self.allocation.fixed)}")

    def output_names(self) -> set:
        """The fixed-area globals and parameters the shader writes (Ci, Oi, ...)."""
        if not hasattr(self, "_outputs"):
            self._outputs = {op.attrs.get("name") for op in walk_ops(self.ir.body)
                             if op.opcode == "output"}
            self._outputs |= {p.name for p in self.ir.params if p.output}
        return self._outputs

    def read_outputs(self, region) -> dict:
        """The values of the shader's outputs (``output_names``), per lane."""
        out = {}
        names = self.output_names()
        for fname, v, at, _ in self.allocation.fixed:
            if fname in names:
                out[fname] = load_value(region, at, v.type)
        return out

    def run(self, region, uniforms=None, lights=(), inputs=None, engine=None, env=None) -> RunResult:
        """Shade ``region`` (see module doc); a displacement, volume or imager
        runs alone on it (pfman.stages, which also chains them with a surface).
        ``env``: the frame (pfman.environment: coordinate systems, options;
        the region's texture memory is added to it)."""
        if engine is not None:
            with ff.engine(engine):
                return self.run(region, uniforms, lights, inputs, env=env)
        if env is not None or region.textures:      # the region's texture memory is known
            env = (env or DEFAULT_ENVIRONMENT).with_textures(region.textures)
        if self.kind in stages.ALONE_KINDS and not lights:
            result = RunResult()
            stages.run_alone(self, region, uniforms, inputs, result, env)
            return result
        if self.kind != "surface":
            raise TypeError(f"run() shades with a surface, or runs a displacement, volume or imager "
                            f"alone (no lights); {self.name} is a {self.kind}")
        lights = [(lt, u) if isinstance(lt, Shader) else (Shader(lt), u) for lt, u in lights]
        inputs = dict(inputs or {})
        P = inputs.get("P")
        self.load_inputs(region, inputs, uniforms)
        result = RunResult()
        items = [part for name, part in self.ir.streams()]
        names = [name for name, part in self.ir.streams()]
        plain = self.streams(uniforms, False, env=env)
        by_ambient = {False: plain}
        sel = self.fixed_address("L"), self.fixed_address("Cl")
        for k, (name, part) in enumerate(zip(names, items)):
            if name != "illum":
                result.parts.append((name, self.run_stream(plain[k][1], region).total))
                continue
            explicit = bool(part.args)
            hw = self.high_water(part)
            for j, (light, lu) in enumerate(lights):
                if explicit and light.ambient:
                    continue
                if light.ambient not in by_ambient:
                    by_ambient[light.ambient] = self.streams(uniforms, light.ambient, env=env)
                lstreams, extra = self._place_light(light, lu, hw, P, region, env)
                cyc = sum(light.run_stream(part, region).total for _, part in lstreams)
                comm = [isa.FloatUnary("neg", sel[0][0] + 4 * i, sel[0][0] + 4 * i, ff.FLOAT32)
                        for i in range(3)] if sel[0] is not None else []
                cyc += sim_run(comm, region).total
                result.parts.append((f"light {j} {light.name}", cyc))
                illum = by_ambient[light.ambient][k][1]
                result.parts.append((f"illum ({light.name})",
                                     self.run_stream(illum, region).total))
        result.outputs = self.read_outputs(region)
        return result

    def _place_light(self, light, uniforms, hw, P, region, env=None):
        """The light's streams with its Ps, L and Cl (and an OpenGL light's
        Cla, Cls) in this surface's communication area (the surface's own
        slots when it has them; else slots at the high-water mark) and its
        working area above."""
        fixed_at, top = {}, hw
        mine = {name: at for name, _, at, _ in self.allocation.fixed}
        # an OpenGL light's ambient and specular colours (seed 4.4) travel like Cl
        extra = tuple(n for n in ("Cla", "Cls") if light.fixed_address(n) is not None)
        for name in ("L", "Cl") + extra:
            if name in mine:
                fixed_at[name] = mine[name]
            else:
                fixed_at[name] = top
                top += 12
        if "P" in mine:
            ps = mine["P"]
        else:
            ps = top
            top += PS_BYTES
            if P is None:
                raise ValueError(f"lights need the surface position: pass inputs['P'] to "
                                 f"{self.name}.run")
        fixed_at["Ps"] = ps
        others = [n for n, v, _, _ in light.allocation.fixed if n not in fixed_at]
        if others:
            raise NotImplementedError(f"light {light.name} has varying parameters "
                                      f"{', '.join(others)}; only Ps, L and Cl are placed")
        need = top + light.allocation.peak
        if need > region.memory_bytes:
            raise MemoryError(
                f"light {light.name} needs {light.allocation.peak} working bytes above "
                f"{self.name}'s high-water mark of {top} bytes (communication area "
                f"included): {need} of {region.memory_bytes} bytes")
        if "P" not in mine:
            store_value(region, ps, codegen.ir.Type(codegen.FLOAT, (3,)), P)
        base = top - light.allocation.fixed_bytes
        return light.streams(uniforms, False, base=base, ps_addr=ps, fixed_at=fixed_at,
                             env=env), need


# ---------------------------------------------------------------- host loads

def store_value(region, addr: int, t, data) -> None:
    """Host store (no PE cycles) of per-lane ``data`` of IR type ``t``:
    numbers rounded to nearest even (binary32) or half-even and saturated
    (fixed point)."""
    n = codegen.count(t)
    fmt = codegen.elem_fmt(t)
    arr = np.asarray(data, dtype=np.float64) if not isinstance(data, (Float, Fixed)) else data
    if isinstance(arr, np.ndarray):
        if arr.ndim == 0 or (arr.ndim == 1 and arr.size == n and n > 1):
            arr = np.broadcast_to(arr.reshape(1, -1) if arr.ndim else arr.reshape(1, 1),
                                  (region.lanes, n))
        arr = arr.reshape(region.lanes, n) if n > 1 else arr.reshape(region.lanes, 1)
    for i in range(n):
        col = arr[:, i]
        a = addr + i * fmt.nbytes
        if fmt == ff.FLOAT32 and not isinstance(arr, (Float, Fixed)):
            # numpy's float64 -> float32 cast is IEEE nearest-even: the same bits
            bits = np.ascontiguousarray(col, dtype=np.float32).view(np.uint32)
            region.store_float(a, Float(bits, fmt), masked=False)
        elif isinstance(fmt, ff.FloatFormat):
            region.store_float(a, Float.from_float(col, fmt), masked=False)
        else:
            region.store(a, Fixed.from_float(col, fmt, rounding="half_even",
                                             overflow="saturate"), masked=False)


def load_value(region, addr: int, t):
    """Per-lane values of IR type ``t`` at ``addr`` (float64; (lanes, n) for arrays)."""
    n = codegen.count(t)
    fmt = codegen.elem_fmt(t)
    cols = []
    for i in range(n):
        a = addr + i * fmt.nbytes
        if fmt == ff.FLOAT32:        # the binary32 bits read as numpy float32: exact
            cols.append(region.word(a, 4).view(np.float32).astype(np.float64))
            continue
        x = region.load_any(a, fmt)
        cols.append(x.to_numpy().astype(np.float64) if isinstance(x, Float) else x.to_float())
    # (n, lanes) stacked, returned as its (lanes, n) transpose (a view)
    return np.stack(cols).T if t.shape else cols[0]


# ---------------------------------------------------------------- region cost
#: The light set of the reports (Table 1 and Table 4 both use it through
#: ``region_cost``): one ambient and one point light of pfman/corpus with
#: these uniform values.  The paper does not say which lights its Table 1
#: used; this choice is ours.
STANDARD_LIGHTS = (("ambientlight", {"intensity": 0.2}),
                   ("pointlight", {"intensity": 12.0, "from": (1.5, 2.0, -1.0)}))
_CORPUS_LIGHTS: dict = {}


def sample_inputs(width: int = 8, height: int = 4) -> dict:
    """Standard globals for a ``width`` x ``height`` region (fixed seed 1): s, t
    at texel centres, P on a plane at z = 3, N jittered around -z, I = +z,
    Cs = 0.8, Os = 1, dPdu = x, dPdv = y, u, v = s, t and du, dv their
    spacing.  Only varying loops make cycles depend on these values."""
    n = width * height
    i = np.arange(n)
    rng = np.random.default_rng(1)
    N = np.stack([rng.uniform(-0.3, 0.3, n), rng.uniform(-0.3, 0.3, n), -np.ones(n)], axis=-1)
    return {"s": (i % width + 0.5) / width, "t": (i // width + 0.5) / height,
            "P": np.stack([i % width / width, i // width / height, np.full(n, 3.0)], axis=-1),
            "N": N, "I": np.tile([0.0, 0.0, 1.0], (n, 1)), "Cs": np.full((n, 3), 0.8),
            "Os": np.ones((n, 3)), "dPdu": np.tile([1.0, 0, 0], (n, 1)),
            "dPdv": np.tile([0, 1.0, 0], (n, 1)),
            "u": (i % width + 0.5) / width, "v": (i // width + 0.5) / height,
            "du": np.full(n, 1 / width), "dv": np.full(n, 1 / height)}


def _light(item) -> tuple:
    """(Shader, uniforms) from (Shader | compiled | corpus light name, uniforms)."""
    lt, u = item
    if isinstance(lt, str):
        if lt not in _CORPUS_LIGHTS:
            path = Path(__file__).resolve().parent / "corpus" / f"{lt}.pf"
            if not path.exists():
                raise FileNotFoundError(f"no corpus light {lt!r} (looked for {path})")
            _CORPUS_LIGHTS[lt] = Shader(compile_file(str(path)))
        lt = _CORPUS_LIGHTS[lt]
    return (lt if isinstance(lt, Shader) else Shader(lt)), u


#: The texture memory of ``region_cost``: a grey RGB image under the name ""
#: -- the default of a string parameter -- so a shader that looks up a
#: texture named by a parameter left at its default can be costed.  A
#: lookup's cycles do not depend on the image, but how many lookups a
#: colour ``texture()`` makes does: one per channel the map has (a channel
#: it lacks is a fill, pfman.host_frame.emit_texture), so the sample map has
#: three, as a colour image does.
SAMPLE_TEXTURES = {"": np.full((4, 4, 3), 0.5)}


def region_cost(compiled, uniforms=None, lights=STANDARD_LIGHTS, variant: str = "exact",
                width: int = 8, height: int = 4, inputs=None, textures=None) -> tuple:
    """``(cycles, us)`` of shading one region with ``compiled`` (a compiled
    shader or a `Shader`) at these uniform values.

    A surface runs with ``lights`` (``[(light, uniforms)]``; a light is a
    `Shader`, a compiled shader or a corpus light's name; default
    ``STANDARD_LIGHTS``); a light runs alone, its ``Ps`` = the sample ``P``.
    Every PE runs every instruction, so the cycles are those of any region
    size (128x64 included) -- except that a varying loop runs until no PE is
    enabled, which depends on the pixels: ``inputs`` (default
    ``sample_inputs(width, height)``) fixes them.  ``textures``: the region's
    texture memory (default ``SAMPLE_TEXTURES``).  ``us`` at ``CLOCK_HZ``."""
    shader = compiled if isinstance(compiled, Shader) else Shader(compiled, variant)
    textures = dict(SAMPLE_TEXTURES if textures is None else textures)
    region = Region(width, height, textures=textures)
    inputs = sample_inputs(width, height) if inputs is None else inputs
    env = DEFAULT_ENVIRONMENT.with_textures(textures)  # the host knows what texture memory holds
    if shader.kind == "surface":
        cycles = shader.run(region, uniforms, [_light(x) for x in lights], inputs, env=env).total
    elif shader.kind in stages.ALONE_KINDS:
        cycles = shader.run(region, uniforms, (), stages.sample_inputs(shader, region, inputs),
                            env=env).total
    else:
        P = inputs.get("P")
        shader.load_inputs(region, {"Ps": P} if shader.fixed_address("Ps") else {}, uniforms)
        store_value(region, shader.allocation.used_bytes, codegen.ir.Type(codegen.FLOAT, (3,)), P)
        cycles = sum(sim_run(part, region).total for _, part in shader.streams(uniforms, env=env))
    return cycles, cycles_to_us(cycles, CLOCK_HZ)
