"""Loaded shading functions, shader instances and lights (seed 4.1, 4.3, 4.4).

Contract
--------
* ``Function``: one pfman surface or light, compiled once on the host
  (``load_functions(text, filename)`` compiles every shader of a source).
  ``params`` maps each parameter name to a ``Param`` (uniform or varying,
  element count, base type, transformation attribute, default, output).
* ``map_sources(function, bindings)`` classifies every slot of a surface's
  fixed area (the varying parameters and standard globals it reads) by who
  fills it:

  ``"machine"``  P and I (the shading node's pre-shade), L, Cl, and a
                 parameter named Cla or Cls (the communication area: the
                 light colours, three of them for an OpenGL light);
  ``"bound"``    a varying parameter bound with GL_BOUND_MATERIAL_EXT: loaded
                 once per frame into the instance's samples (seed 6.2.2);
  ``"vertex"``   what the rendering nodes interpolate and transfer (seed
                 6.2.1): the standard globals of ``VERTEX_GLOBALS`` and every
                 other varying parameter (bound GL_MATERIAL_EXT, the default:
                 glMaterial's value at each vertex, or the shader's default);
  ``None``       outputs (Ci, Oi, ...), not transferred.

  A pfman-style shader's declared parameters are all transferred (its
  declaration is its map, seed 3.2); a RenderMan-style shader's implicit
  globals are transferred when the checker found them read.  A global the
  machine cannot supply (du, dv, Ol, ...) raises ``GLError``.
* Uniform parameters are always bound: their value cannot change between the
  primitives of a frame, so glShaderParameterBindingEXT(uniform,
  GL_MATERIAL_EXT) is an error.  An instance's uniform value is its
  glBoundMaterialEXT value, else the context's OpenGL state of that name
  (glLightModel's gl_light_model_ambient), else the shader's default.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from pfman import codegen
from pfman.types import STRING

from ..compose import MapField, MapLayout
from ..shading_node import COMM_NAMES, ShaderSource, remember_compiled
from .constants import GL_BOUND_MATERIAL_EXT, GL_MATERIAL_EXT
from .errors import GLError

CORPUS = Path(__file__).resolve().parents[2] / "pfman" / "corpus"
#: Standard globals the rendering nodes supply per vertex.
VERTEX_GLOBALS = ("N", "Ng", "Cs", "Os", "s", "t", "u", "v", "dPdu", "dPdv")
MACHINE_GLOBALS = ("P", "I") + COMM_NAMES


@dataclass
class Param:
    name: str
    uniform: bool
    count: int
    base: object
    attribute: str | None
    default: object
    output: bool
    value: object                 # the IR Value

    @property
    def is_string(self) -> bool:
        return self.base == STRING


@dataclass
class Function:
    name: str
    kind: str
    source: ShaderSource
    compiled: object
    params: dict = field(default_factory=dict)
    globals_read: set = field(default_factory=set)

    @property
    def three_colours(self) -> bool:
        """A light that provides Cla and Cls, or a surface that reads them."""
        names = {n for n, *_ in self.compiled.allocation.fixed}
        return {"Cla", "Cls"} <= names


def _params(compiled) -> dict:
    out = {}
    for p in compiled.ssa.params:
        t = p.value.type
        default = p.default.value if hasattr(p.default, "value") else None
        out[p.name] = Param(p.name, p.value.uniform, codegen.count(t), t.base, t.attribute,
                            default, p.output, p.value)
    return out


def load_functions(text: str, filename: str) -> list:
    """Compile every shader in ``text`` (GLError with the diagnostics if any fails)."""
    import pfman
    parsed = pfman.parse_source(text, filename)
    if not parsed.ok:
        raise GLError("glLoadExtensionCodeEXT", filename, parsed.render())
    out = []
    for sh in parsed.program.shaders:
        try:
            compiled = pfman.compile_source(text, filename, shader=sh.name)
        except pfman.CompileError as e:
            raise GLError("glLoadExtensionCodeEXT", filename, str(e)) from None
        program = compiled.check.program
        sdef = next(s for s in program.shaders if s.name == sh.name)
        read = {k for k, g in sdef.globals_used.items() if g.read}
        src = ShaderSource(text, filename, sh.name)
        remember_compiled(src, compiled)
        out.append(Function(sh.name, compiled.kind, src, compiled, _params(compiled), read))
    return out


def resolve_source(code: str) -> tuple:
    """(text, filename) of glLoadExtensionCodeEXT's argument: pfman source text,
    a path, or a file name in pfman/corpus."""
    if re.search(r"\b(surface|light)\s+\w+\s*\(", code) and ("\n" in code or "{" in code):
        return code, "<glLoadExtensionCodeEXT>"
    for path in (Path(code), CORPUS / code, CORPUS / f"{code}.pf"):
        if path.is_file():
            return path.read_text(encoding="utf-8"), str(path)
    raise GLError("glLoadExtensionCodeEXT", code,
                  f"is neither pfman source text nor a file (looked for {code!r} and in {CORPUS})")


def map_sources(function: Function, bindings: dict) -> dict:
    """name -> "machine" | "bound" | "vertex" | None for every fixed-area slot."""
    out = {}
    for name, v, at, nbytes in function.compiled.allocation.fixed:
        p = function.params.get(name)
        if p is not None:
            if p.output:
                out[name] = None
            elif name in MACHINE_GLOBALS:
                out[name] = "machine"
            elif bindings.get(name) == GL_BOUND_MATERIAL_EXT:
                out[name] = "bound"
            else:
                out[name] = "vertex"
            continue
        if name not in function.globals_read:
            out[name] = None
        elif name in MACHINE_GLOBALS:
            out[name] = "machine"
        elif name in VERTEX_GLOBALS:
            out[name] = "vertex"
        else:
            raise GLError("glNewShaderEXT", function.name,
                          f"reads the standard parameter {name}, which the machine does not "
                          f"supply (it supplies {', '.join(VERTEX_GLOBALS + MACHINE_GLOBALS)})")
    return out


def map_layout(shader_id: int, function: Function, sources: dict) -> MapLayout:
    """The instance's transfer map: its "vertex" slots in address order."""
    fields = []
    for name, v, at, nbytes in function.compiled.allocation.fixed:
        if sources.get(name) != "vertex":
            continue
        fmt = codegen.elem_fmt(v.type)
        fields.append(MapField(name, at, fmt, codegen.count(v.type)))
    return MapLayout(shader_id, tuple(fields))


@dataclass
class Instance:
    """A shader instance (seed 4.3): a function and its bindings and bound values."""

    shader_id: int
    function: Function
    bindings: dict = field(default_factory=dict)       # name -> GL_*MATERIAL_EXT
    bound: dict = field(default_factory=dict)          # name -> value
    defining: bool = True
    _layout: object = None

    @property
    def name(self) -> str:
        return self.function.name

    def sources(self) -> dict:
        return map_sources(self.function, self.bindings)

    @property
    def layout(self) -> MapLayout:
        if self._layout is None:
            self._layout = map_layout(self.shader_id, self.function, self.sources())
        return self._layout

    def bind(self, name: str, how: int) -> None:
        p = self.function.params.get(name)
        if p is None:
            raise GLError("glShaderParameterBindingEXT", name,
                          f"is not a parameter of {self.name} (its parameters: "
                          f"{', '.join(self.function.params)})")
        if how not in (GL_MATERIAL_EXT, GL_BOUND_MATERIAL_EXT):
            raise GLError("glShaderParameterBindingEXT", how,
                          "expected GL_MATERIAL_EXT or GL_BOUND_MATERIAL_EXT")
        if p.uniform and how == GL_MATERIAL_EXT:
            raise GLError("glShaderParameterBindingEXT", name,
                          f"is a uniform parameter of {self.name}: it can only be bound "
                          f"(GL_BOUND_MATERIAL_EXT), since it cannot change between the "
                          f"primitives of a frame (seed 6.2.2)")
        if p.output or name in MACHINE_GLOBALS:
            raise GLError("glShaderParameterBindingEXT", name,
                          f"is {'an output' if p.output else 'supplied by the machine'} in "
                          f"{self.name}; it cannot be bound")
        self.bindings[name] = how
        self._layout = None


@dataclass
class Light:
    light_id: int
    function: Function
    uniforms: dict = field(default_factory=dict)
    enabled: bool = False

    @property
    def name(self) -> str:
        return self.function.name


def check_value(call: str, function: Function, name: str, values, rgba: bool = False):
    """``values`` as the host value of parameter ``name`` (a float, a tuple of
    floats, or a string); GLError naming the call for a wrong length/type."""
    p = function.params[name]
    if p.is_string:
        if isinstance(values, (int,)) and not isinstance(values, bool):
            return str(values)               # a texture object's name
        if not isinstance(values, str):
            raise GLError(call, name, f"is a string parameter of {function.name}; got "
                          f"{values!r}")
        return values
    if isinstance(values, str):
        raise GLError(call, name, f"is a numeric parameter of {function.name}; got {values!r}")
    try:
        flat = [float(x) for x in (values if hasattr(values, "__len__") else [values])]
    except (TypeError, ValueError):
        raise GLError(call, name, f"expects numbers, got {values!r}") from None
    if rgba and p.count == 3 and len(flat) == 4:
        flat = flat[:3]
    if len(flat) == 1 and p.count > 1 and not rgba:
        flat = flat * p.count
    if len(flat) != p.count:
        extra = " (or 4, RGBA)" if rgba and p.count == 3 else ""
        raise GLError(call, name, f"{function.name}'s parameter {name} takes {p.count} "
                      f"value(s){extra}, got {len(flat)}")
    return flat[0] if p.count == 1 else tuple(flat)
