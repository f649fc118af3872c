"""Shading nodes: a composed region shaded on a 128x64 SIMD array.

With S shading nodes, node k shades regions k, k+S, k+2S, ... (seed 5.1);
``shade_region(plan, job)`` is what one node does with one region, and runs
in any process (it is what the executors are given).  The node's
microprocessor rebuilds each shader from its source once per process and
keeps its instruction streams until a uniform parameter changes (seed 6.1.6:
the cache of ``pfman.runtime.Shader``, one per instance and per light).

Pixel memory of one PE (256 bytes)
----------------------------------
* ``[0, ...)``: each instance's own memory map (pfman.allocate) on the lanes
  that use it -- the transfer writes its map into the instance's fixed area,
  the composition network's I/O, no PE cycles (seed 6.2.1);
* ``[240, 252)`` the surface position P, ``[252, 254)`` the compare
  constant, ``[254, 256)`` the shader ID, and below 240 one *select flag*
  byte per instance present: the machine's own bytes, so every surface and
  light must fit below them (``MemoryError`` names the bytes).

What a region costs (everything its array executes)
---------------------------------------------------
1. *pre-shade* (seed 6.1.5.2): P is rebuilt from the 4-byte depth the
   transfer carries, once for the whole region: P_h = A X + B Y + C Z + D with
   the inverse projection (``PreShade``).  A X + B Y + D is what PixelFlow's
   linear expression evaluator broadcasts to every PE; we load it (binary32)
   with no PE cycles charged.  The array computes C Z + (A X + B Y + D) per
   component and, when w is not constant, 1/w and three products: binary32
   Broadcast / FloatBinary instructions, charged.
2. *select flags*: once per region and instance, its shader ID broadcast
   (2 bytes) and compared (16-bit equality, ``CompareTo``) with the
   transferred ID into the instance's flag byte ("select" of that instance).
   To *select* an instance: ``EnablePush``, ``EnableAnd`` of its flag;
   ``EnablePop`` after.  Every stream of an instance runs under it.
3. *load*: under the instance's enable set, P (and I = P - E) moved into the
   instance's own slots, and its bound varying parameters broadcast there
   (seed 6.2.2: loaded into the pixel memory of the samples that use it).
4. Interleaving (seed 6.1.5.1, Figure 9), phase by phase (phase k = every
   instance's k-th illuminance): each instance runs its segment before it
   (pre-illum, or the post-illum of the previous one); then each enabled light
   runs **once** and every instance whose illum stream uses it runs that
   stream.  (A surface with two illuminance statements -- pf_plastic's
   explicit loop and its ambient() -- makes a second phase, in which the
   lights run again: once per phase, not once per surface.)  The light runs
   with every PE enabled, above the retained high-water mark of the greediest
   instance present, writing its L, Cl (and an OpenGL light's Cla, Cls) into
   a communication area just above that mark; L is negated there
   (surface to light, three float negations, charged to the light); each user
   then copies what it reads into its own slots (Moves under its enable set,
   "comm") and runs its illum stream.  When only one instance uses a light in
   the region, the light runs under that instance's enable set directly in
   its slots, as ``Shader.run`` does (no copies).  If the shared area does not
   fit below the machine's bytes, that light runs once per user instead
   (recorded in ``RegionResult.unshared_lights``).  (PixelFlow's compiler
   reserved one communication area in every shader's memory map, seed 6.3;
   ours gives each surface its own L and Cl slots, so the machine finds a
   common area at run time and copies from it.)  Explicit ``illuminance``
   streams skip ambient lights (RenderMan).
5. The final post-illum segments; Ci is read back from each instance's slot.

Memory in use: ``RegionResult.peak_bytes`` is the top of what the region's
streams used -- every instance's fixed and working areas, and each light's
communication slots and working area where the node placed it -- and
``base_bytes`` what the machine leaves below its own bytes (``MACHINE_BASE``
less one select flag per instance); ``bytes_free`` is their difference (the
pre-shade's scratch, used before any shader runs, is not counted).

Cycles never depend on addresses, so a region covered by one instance costs
``Shader.run``'s cycles for its streams and lights, plus the machine's own
parts (pre-shade, select, load).  ``RegionResult.cycles_unshared`` is what
the region would cost if every surface ran every light itself (m * n light
executions instead of n).
"""
from __future__ import annotations

import hashlib
import threading
from dataclasses import dataclass, field

import numpy as np

import fixedfloat as ff
from fixedfloat import FLOAT32, FixedFormat
from fixedfloat.costs import CLOCK_HZ, cycles_to_us

from . import isa
from .execute import run as sim_run
from .memory import Region
from .raster import region_origin

MEMORY_BYTES = 256
ID_ADDR = 254                  # the shader ID (2 bytes, seed 6.2.1)
CONST_ADDR = 252               # the ID compare constant
P_ADDR = 240                   # the surface position (3 x binary32), the lights' Ps
MACHINE_BASE = P_ADDR          # surfaces and lights stay below this, less the select flags
PRESHADE_BYTES = 24            # Z, w's linear term, a temporary (binary32 each) + slack
ID_FMT = FixedFormat(16, 0, False)
COMM_NAMES = ("L", "Cl", "Cla", "Cls")     # what a light hands to the surfaces
THREE_COLOURS = ("Cla", "Cls")             # an OpenGL light's ambient and specular colours


# ---------------------------------------------------------------- specifications

@dataclass(frozen=True)
class ShaderSource:
    """A pfman function the shading nodes compile themselves."""

    source: str
    filename: str
    function: str

    @property
    def digest(self) -> str:
        h = hashlib.sha256()
        for part in (self.source, self.filename, self.function):
            h.update(part.encode() + b"\0")
        return h.hexdigest()


@dataclass
class InstanceSpec:
    """A shader instance as a shading node needs it: its ID, function,
    variant, uniform values and bound varying values (name -> value)."""

    shader_id: int
    name: str
    source: ShaderSource
    variant: str = "exact"
    uniforms: dict = field(default_factory=dict)
    bound_varying: dict = field(default_factory=dict)
    layout: object = None                  # its sim.compose.MapLayout


@dataclass
class LightSpec:
    light_id: int
    name: str
    source: ShaderSource
    uniforms: dict = field(default_factory=dict)
    variant: str = "exact"


@dataclass
class PreShade:
    """P_h[i] = lin[i] + C[i] * Z for i in x, y, z, w, where lin[i] = A[i] X +
    B[i] Y + D[i] at the sample's window position (X, Y); P = P_h.xyz / P_h.w
    (skipped when ``w_constant``: P_h.w == 1 everywhere).  ``eye``: "origin"
    (I = P), ("point", xyz) (I = P - E) or ("direction", xyz) (I = xyz)."""

    A: tuple
    B: tuple
    C: tuple
    D: tuple
    w_constant: bool
    eye: object = "origin"


@dataclass
class FramePlan:
    """Everything the shading nodes get once per frame (seed 6.2.2: over the
    geometry network): instances, enabled lights in order, the pre-shade,
    texture memory, the sample grid and region size, the engine."""

    instances: dict
    lights: list
    preshade: PreShade
    grid: object
    region_w: int = 128
    region_h: int = 64
    textures: dict = field(default_factory=dict)
    engine: str = "fast"


@dataclass
class RegionJob:
    index: int
    ids: np.ndarray
    z: np.ndarray
    maps: dict
    transfer_bytes: int = 0


@dataclass
class RegionResult:
    index: int
    colors: np.ndarray                     # (lanes, 3) float64, 0 where nothing is drawn
    parts: list = field(default_factory=list)
    instances: list = field(default_factory=list)
    lights: list = field(default_factory=list)
    light_runs: int = 0
    light_runs_unshared: int = 0
    cycles_unshared: int = 0
    unshared_lights: list = field(default_factory=list)
    transfer_bytes: int = 0
    samples: dict = field(default_factory=dict)   # shader ID -> samples it covers
    peak_bytes: int = 0                   # top of the pixel memory the streams used
    base_bytes: int = MACHINE_BASE        # what the machine leaves below its own bytes

    @property
    def bytes_free(self) -> int:
        return self.base_bytes - self.peak_bytes

    @property
    def cycles(self) -> int:
        return sum(c for _, _, c in self.parts)

    @property
    def us(self) -> float:
        return cycles_to_us(self.cycles, CLOCK_HZ)

    def cycles_of(self, kind: str, owner=None) -> int:
        return sum(c for k, o, c in self.parts if k == kind and (owner is None or o == owner))


# ---------------------------------------------------------------- shader cache

_COMPILED: dict = {}
_SHADERS: dict = {}


def remember_compiled(src: ShaderSource, compiled) -> None:
    """Record a function the host compiled, so that shading nodes forked from
    this process (the default process pool) do not compile it again."""
    _COMPILED.setdefault(src.digest, compiled)


def compiled_shader(src: ShaderSource):
    """The compiled function (cached per process by source digest)."""
    key = src.digest
    c = _COMPILED.get(key)
    if c is None:
        import pfman
        c = pfman.compile_source(src.source, src.filename, shader=src.function)
        _COMPILED[key] = c
    return c


def shader_for(role: str, ident: int, src: ShaderSource, variant: str):
    """The ``pfman.runtime.Shader`` of instance / light ``ident`` (one per ID,
    so each keeps its own stream cache across frames)."""
    from pfman.runtime import Shader
    key = (role, ident, src.digest, variant)
    s = _SHADERS.get(key)
    if s is None:
        s = Shader(compiled_shader(src), variant)
        _SHADERS[key] = s
    return s


def fixed_slots(shader) -> dict:
    """name -> (address, Value) of a shader's fixed area."""
    return {name: (at, v) for name, v, at, _ in shader.allocation.fixed}


# ---------------------------------------------------------------- the node

class _Node:
    """One region on one shading node (see module doc)."""

    def __init__(self, plan: FramePlan, job: RegionJob):
        self.plan, self.job = plan, job
        self.region = Region(plan.region_w, plan.region_h, MEMORY_BYTES)
        self.region.textures.update(plan.textures)
        self.result = RegionResult(job.index, np.zeros((self.region.lanes, 3)),
                                   transfer_bytes=job.transfer_bytes)
        self.ids = sorted(int(s) for s in job.maps)
        self.base = MACHINE_BASE - len(self.ids)      # below the select flags
        self.result.base_bytes = self.base
        self.shaders = {sid: shader_for("surface", sid, plan.instances[sid].source,
                                        plan.instances[sid].variant) for sid in self.ids}
        self.lights = [(lt, shader_for("light", lt.light_id, lt.source, lt.variant))
                       for lt in plan.lights]

    # -- running ------------------------------------------------------
    def run(self, kind: str, owner, stream, shader=None) -> int:
        if not stream:
            return 0
        res = shader.run_stream(stream, self.region) if shader is not None else \
            sim_run(stream, self.region)
        self.result.parts.append((kind, owner, res.total))
        return res.total

    def flag(self, sid: int) -> int:
        return MACHINE_BASE - 1 - self.ids.index(sid)

    def select_flags(self) -> None:
        for sid in self.ids:
            self.run("select", sid, [isa.Broadcast(CONST_ADDR, ID_FMT, sid),
                                     isa.CompareTo("eq", self.flag(sid), ID_ADDR, CONST_ADDR,
                                                   ID_FMT, ID_FMT)])

    def select(self, sid: int) -> list:
        return [isa.EnablePush(), isa.EnableAnd(self.flag(sid))]

    # -- the transfer (host writes, no cycles) --------------------------
    def transfer(self) -> None:
        """The composition network's writes: the shader ID and each instance's
        map into its fixed-area slots, on its lanes (host writes, no cycles).
        Elements of 1, 2, 4 or 8 bytes go in as words (``Region.store_word``,
        merged with what other instances' lanes hold at that address)."""
        reg = self.region
        reg.store_word(ID_ADDR, np.asarray(self.job.ids, dtype=np.uint16), 2, masked=False)
        for sid in self.ids:
            lanes, payload = self.job.maps[sid]
            slots = fixed_slots(self.shaders[sid])
            col = 0
            for f in self.plan.instances[sid].layout.fields:
                at, _ = slots[f.name]
                nb = f.fmt.nbytes
                for i in range(f.count):
                    part = np.ascontiguousarray(payload[:, col:col + nb])
                    if nb in (1, 2, 4, 8):
                        word = reg.word(at + i * nb, nb)
                        word[lanes] = part.view(f"<u{nb}").reshape(-1)
                        reg.store_word(at + i * nb, word, nb, masked=False)
                    else:
                        reg.mem[at + i * nb:at + (i + 1) * nb, lanes] = part.T
                    col += nb

    def check_memory(self) -> int:
        """The pre-shade scratch address; MemoryError if anything overlaps
        the machine's bytes."""
        top = 0
        for sid in self.ids:
            sh = self.shaders[sid]
            if sh.allocation.used_bytes > self.base:
                raise MemoryError(
                    f"surface {sh.name} (shader ID {sid}) uses {sh.allocation.used_bytes} bytes "
                    f"of pixel memory; the machine keeps the top {MEMORY_BYTES - self.base} "
                    f"(P, shader ID, compare constant, one select flag per instance in the "
                    f"region): at most {self.base}")
            top = max(top, sh.allocation.fixed_bytes)
            self.result.peak_bytes = max(self.result.peak_bytes, sh.allocation.used_bytes)
        if top + PRESHADE_BYTES > self.base:
            raise MemoryError(f"no room for the pre-shade's {PRESHADE_BYTES} bytes above the "
                              f"fixed areas ({top} bytes) and below {self.base}")
        return top

    # -- pre-shade ----------------------------------------------------
    def preshade(self, scratch: int) -> None:
        pre, plan = self.plan.preshade, self.plan
        g = plan.grid
        lanes = np.arange(self.region.lanes)
        cx0, r0 = region_origin(g, self.job.index, plan.region_w, plan.region_h)
        X = (cx0 + lanes % plan.region_w + 0.5) / g.n
        Y = (g.rows - 1 - (r0 + lanes // plan.region_w) + 0.5) / g.n
        z_at, w_at, t_at = scratch, scratch + 4, scratch + 8
        reg = self.region

        def load(addr, values):     # the linear expression evaluator's result
            bits = np.asarray(values, dtype=np.float64).astype(np.float32).view(np.uint32)
            reg.store_word(addr, bits, 4, masked=False)

        reg.store_word(z_at, np.asarray(self.job.z, dtype=np.float32).view(np.uint32), 4,
                       masked=False)
        lin = [(pre.A[i] * X + pre.B[i] * Y) + pre.D[i] for i in range(4)]
        for i in range(3):
            load(P_ADDR + 4 * i, lin[i])
        stream = []
        for i in range(3):
            if pre.C[i] != 0:
                stream += [isa.Broadcast(t_at, FLOAT32, float(pre.C[i])),
                           isa.FloatBinary("mul", t_at, t_at, z_at, FLOAT32),
                           isa.FloatBinary("add", P_ADDR + 4 * i, t_at, P_ADDR + 4 * i, FLOAT32)]
        if not pre.w_constant:
            load(w_at, lin[3])
            if pre.C[3] != 0:
                stream += [isa.Broadcast(t_at, FLOAT32, float(pre.C[3])),
                           isa.FloatBinary("mul", t_at, t_at, z_at, FLOAT32),
                           isa.FloatBinary("add", w_at, t_at, w_at, FLOAT32)]
            stream += [isa.Broadcast(t_at, FLOAT32, 1.0),
                       isa.FloatBinary("div", t_at, t_at, w_at, FLOAT32)]
            stream += [isa.FloatBinary("mul", P_ADDR + 4 * i, P_ADDR + 4 * i, t_at, FLOAT32)
                       for i in range(3)]
        self.run("pre-shade", None, stream)

    def load_instance(self, sid: int) -> list:
        """P, I and the bound varying parameters into ``sid``'s own slots."""
        from pfman import codegen
        sh, spec = self.shaders[sid], self.plan.instances[sid]
        slots = fixed_slots(sh)
        out = []
        if "P" in slots:
            out.append(isa.Move(slots["P"][0], P_ADDR, 12))
        if "I" in slots:
            at = slots["I"][0]
            eye = self.plan.preshade.eye
            if eye == "origin":
                out.append(isa.Move(at, P_ADDR, 12))
            elif eye[0] == "point":
                for i in range(3):
                    out += [isa.Broadcast(at + 4 * i, FLOAT32, float(eye[1][i])),
                            isa.FloatBinary("sub", at + 4 * i, P_ADDR + 4 * i, at + 4 * i,
                                            FLOAT32)]
            else:
                out += [isa.Broadcast(at + 4 * i, FLOAT32, float(eye[1][i])) for i in range(3)]
        for name, value in spec.bound_varying.items():
            at, v = slots[name]
            fmt, n = codegen.elem_fmt(v.type), codegen.count(v.type)
            vals = np.broadcast_to(np.asarray(value, dtype=np.float64).reshape(-1), (n,)) \
                if np.size(value) in (1, n) else None
            if vals is None:
                raise ValueError(f"bound value of {name} for {sh.name}: {np.size(value)} "
                                 f"values, expected {n}")
            out += [isa.Broadcast(at + i * fmt.nbytes, fmt, float(vals[i]), overflow="saturate")
                    for i in range(n)]
        return out

    # -- lights -------------------------------------------------------
    def place_light(self, light, lu, names_at: dict, top: int):
        """The light's streams with its fixed-area outputs at ``names_at``
        (plus slots from ``top`` for the ones not given) and its working
        area above; returns (stream, L address or None)."""
        fixed_at = {"Ps": P_ADDR}
        own = fixed_slots(light)
        for name in own:
            if name == "Ps":
                continue
            if name not in COMM_NAMES:
                raise NotImplementedError(
                    f"light {light.name} has varying parameter {name}; a light reads only Ps "
                    f"and writes {', '.join(COMM_NAMES)}")
        for name in [n for n in COMM_NAMES if n in own or n in ("L", "Cl")]:
            if name in names_at:
                fixed_at[name] = names_at[name]
            else:
                fixed_at[name] = top
                top += 12
        need = top + light.allocation.peak
        if need > self.base:
            return None, need
        self.result.peak_bytes = max(self.result.peak_bytes, need)
        base = top - light.allocation.fixed_bytes
        streams = light.streams(lu, False, base=base, ps_addr=P_ADDR, fixed_at=fixed_at)
        return [ins for _, part in streams for ins in part], fixed_at

    def neg_L(self, at: int) -> list:
        return [isa.FloatUnary("neg", at + 4 * i, at + 4 * i, FLOAT32) for i in range(3)]

    def light_phase(self, k: int, active: list, hw: int) -> None:
        res = self.result
        for spec, light in self.lights:
            users = [sid for sid in active
                     if not (self.explicit[sid][k] and light.ambient)]
            if not users:
                continue
            if spec.light_id not in res.lights:
                res.lights.append(spec.light_id)
            res.light_runs_unshared += len(users)
            placed = None
            if len(users) > 1:
                stream, fixed_at = self.place_light(light, spec.uniforms, {}, hw)
                if stream is not None:
                    placed = stream, fixed_at
                else:                           # fixed_at: the bytes it would need
                    res.unshared_lights.append((spec.light_id, fixed_at))
            if placed is not None:
                stream, fixed_at = placed
                reads_L = any("L" in fixed_slots(self.shaders[u]) for u in users)
                c = self.run("light", spec.light_id, stream, light)
                if reads_L:
                    c += self.run("light", spec.light_id, self.neg_L(fixed_at["L"]))
                res.light_runs += 1
                res.cycles_unshared += c * (len(users) - 1)
                for u in users:
                    slots = fixed_slots(self.shaders[u])
                    moves = [isa.Move(slots[n][0], fixed_at[n], 12) for n in COMM_NAMES
                             if n in slots and n in fixed_at]
                    self.run("select", u, self.select(u))
                    c_comm = self.run("comm", u, moves)
                    res.cycles_unshared -= c_comm
                    self.run("illum", u, self.illum[u][light.ambient][k], self.shaders[u])
                    self.run("select", u, [isa.EnablePop()])
                continue
            for u in users:                     # one user, or no room to share
                sh = self.shaders[u]
                slots = fixed_slots(sh)
                names_at = {n: slots[n][0] for n in COMM_NAMES if n in slots}
                stream, fixed_at = self.place_light(light, spec.uniforms, names_at,
                                                    sh.high_water(self.items[u][k]))
                if stream is None:
                    raise MemoryError(
                        f"light {light.name} (light ID {spec.light_id}) needs "
                        f"{light.allocation.peak} working bytes above surface {sh.name}'s "
                        f"high-water mark and communication slots: {fixed_at} of "
                        f"{self.base} bytes")
                self.run("select", u, self.select(u))
                self.run("light", spec.light_id, stream, light)
                if "L" in slots:
                    self.run("light", spec.light_id, self.neg_L(fixed_at["L"]))
                res.light_runs += 1
                self.run("illum", u, self.illum[u][light.ambient][k], sh)
                self.run("select", u, [isa.EnablePop()])

    # -- the region ---------------------------------------------------
    def shade(self) -> RegionResult:
        res = self.result
        res.instances = list(self.ids)
        if not self.ids:
            return res
        scratch = self.check_memory()
        self.transfer()
        self.preshade(scratch)
        self.select_flags()
        self.segments, self.illum, self.items, self.explicit = {}, {}, {}, {}
        for sid in self.ids:
            sh, spec = self.shaders[sid], self.plan.instances[sid]
            parts = sh.ir.streams()
            plain = sh.streams(spec.uniforms, False)
            amb = sh.streams(spec.uniforms, True)
            self.segments[sid] = [plain[i][1] for i in range(0, len(parts), 2)]
            self.items[sid] = [parts[i][1] for i in range(1, len(parts), 2)]
            self.explicit[sid] = [bool(it.args) for it in self.items[sid]]
            self.illum[sid] = {False: [plain[i][1] for i in range(1, len(parts), 2)],
                               True: [amb[i][1] for i in range(1, len(parts), 2)]}
        phases = max(len(self.items[s]) for s in self.ids)
        for k in range(phases + 1):
            for sid in self.ids:
                if k >= len(self.segments[sid]):
                    continue
                self.run("select", sid, self.select(sid))
                if k == 0:
                    self.run("load", sid, self.load_instance(sid))
                self.run("pre_illum" if k == 0 else "post_illum", sid, self.segments[sid][k],
                         self.shaders[sid])
                self.run("select", sid, [isa.EnablePop()])
            if k == phases:
                break
            active = [s for s in self.ids if k < len(self.items[s])]
            hw = 0
            for s in self.ids:
                sh = self.shaders[s]
                hw = max(hw, sh.high_water(self.items[s][k]) if s in active
                         else sh.allocation.fixed_bytes)
            self.light_phase(k, active, hw)
        res.cycles_unshared += res.cycles
        from pfman.runtime import load_value
        for sid in self.ids:
            sh = self.shaders[sid]
            ci = fixed_slots(sh).get("Ci")
            if ci is None:
                raise ValueError(f"surface {sh.name} (shader ID {sid}) never writes Ci")
            lanes = self.job.maps[sid][0]
            res.colors[lanes] = load_value(self.region, ci[0], ci[1].type)[lanes]
        return res


#: fixedfloat's cycle counters and engine choice are per process, not per
#: thread: regions shade one at a time in a process (threads of a dask worker
#: or a ThreadPoolExecutor wait here; use processes for parallel shading).
_LOCK = threading.Lock()


def shade_region(plan: FramePlan, job: RegionJob) -> RegionResult:
    """Shade one composed region (module doc) on ``plan.engine``."""
    with _LOCK, ff.engine(plan.engine):
        return _Node(plan, job).shade()
