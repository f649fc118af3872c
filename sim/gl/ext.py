"""Shading state: glMaterial, glLight, textures and the seed's EXT calls (section 4).

Choices where the seed is silent (written down here, used by sim.gl):

* ``glLoadExtensionCodeEXT(code)`` takes pfman source text, a path, or a file
  name of pfman/corpus, compiles every shader in it at once (errors raise with
  the compiler's ``file:line:col`` diagnostics) and returns their names.  The
  OpenGL shader (opengl.pf), the unlit surface used with GL_LIGHTING disabled
  (constant.pf) and the OpenGL light (opengl_light.pf) are loaded by every
  context.
* ``glNewShaderEXT(name)`` -> shader ID (from 3 up; 1 is the OpenGL shader,
  2 its unlit twin, 0 means "nothing drawn").  Between it and
  ``glEndShaderEXT`` only glShaderParameterBindingEXT and glBoundMaterialEXT
  may be called for the instance; glBoundMaterialEXT of a varying parameter
  not bound yet binds it (GL_BOUND_MATERIAL_EXT).  ``glBoundMaterialEXT(face, pname, value)``
  has glMaterial's arguments and sets a bound value of the instance being
  defined, or else of the current one.  Bound values are per frame (seed
  6.2.2): the value in effect at glFinish is the frame's.
* ``glMaterial`` names: the OpenGL ones (constants.MATERIAL_PARAMETERS) or any
  parameter name of a loaded surface.  A name no loaded surface has, one that
  is uniform in every surface that has it (use glBoundMaterialEXT), or a
  wrong number of values raises.  Materials are one-sided: GL_BACK alone
  raises.  With GL_COLOR_MATERIAL enabled, glColor also sets the material
  names chosen by glColorMaterial (default GL_AMBIENT_AND_DIFFUSE).
* Lights are per frame too (every region runs the lights enabled at
  glFinish with their parameters then, seed 6.1.5.1).  ``glLightfv``
  transforms GL_POSITION (homogeneous) and GL_SPOT_DIRECTION (upper 3x3) by the
  current modelview, as OpenGL does, and so any pfman light parameter with a
  transformation attribute (point: the modelview, vector: its 3x3, normal:
  the inverse transpose); GL_SPOT_CUTOFF (degrees, 0..90 or 180) is stored as
  its cosine (sim.gl.hostmath).  GL_LIGHT0 starts with diffuse and specular
  (1, 1, 1), the others with black, all at (0, 0, 1, 0), disabled.
* Textures: glGenTextures / glBindTexture / glTexImage2D (level 0,
  GL_UNSIGNED_BYTE scaled to [0, 1] or GL_FLOAT; GL_RED, GL_LUMINANCE, GL_RGB,
  GL_RGBA).  A texture's name in texture memory is its object number as a
  string: set a shader's string parameter to the number (or its string).
  Texture memory holds 64 MB (width x height x channels x bytes per
  component); an image that does not fit raises and changes nothing.
  A texture object may also hold a shadow map rendered by the machine
  (glBeginShadowMapEXT / glEndShadowMapEXT, sim.gl.shadowpass); the maps a
  frame sends to the shading nodes are those named by a string uniform of an
  instance drawn or of an enabled light.
"""
from __future__ import annotations

import numpy as np

from ..shading_node import THREE_COLOURS
from . import hostmath as hm
from .constants import (FORMAT_CHANNELS, GL_AMBIENT_AND_DIFFUSE, GL_BACK,
                        GL_BOUND_MATERIAL_EXT, GL_FRONT, GL_MATERIAL_EXT,
                        GL_FRONT_AND_BACK, GL_LIGHT0, GL_LIGHT_MODEL_AMBIENT, GL_MAX_LIGHTS,
                        GL_OPENGL_SHADER_EXT, GL_OPENGL_UNLIT_SHADER_EXT, GL_POSITION,
                        GL_SPOT_CUTOFF, GL_SPOT_DIRECTION, GL_TEXTURE_2D, GL_UNSIGNED_BYTE,
                        LIGHT_PARAMETERS, MATERIAL_PARAMETERS, RGBA_NAMES,
                        TEXTURE_MEMORY_BYTES, TYPE_BYTES)
from .errors import GLError
from .shaders import Instance, Light, check_value, load_functions, resolve_source

_LOADED: dict = {}            # (text, filename) -> [Function]: compiled once per process
FIRST_SHADER_ID = 3
FIRST_LIGHT_EXT = GL_LIGHT0 + GL_MAX_LIGHTS


def _functions(text: str, filename: str) -> list:
    key = (text, filename)
    if key not in _LOADED:
        _LOADED[key] = load_functions(text, filename)
    return _LOADED[key]


class ShadingState:
    """Mixin: materials, lights, instances, textures (module doc)."""

    def _init_shading(self) -> None:
        self.functions: dict = {}
        self.instances: dict = {}
        self.lights: dict = {}
        self.material: dict = {}                 # replaced, never changed in place
        self.gl_state = {"gl_light_model_ambient": (0.2, 0.2, 0.2)}
        self.color_material = GL_AMBIENT_AND_DIFFUSE
        self.current_shader = GL_OPENGL_SHADER_EXT
        self.defining: Instance | None = None
        self._next_shader = FIRST_SHADER_ID
        self._next_light = FIRST_LIGHT_EXT
        self.texture_objects: dict = {}          # id -> (image, bytes)
        self.bound_texture = 0
        self._next_texture = 1
        for code in ("opengl.pf", "constant.pf", "opengl_light.pf"):
            self.glLoadExtensionCodeEXT(code)
        for sid, name in ((GL_OPENGL_SHADER_EXT, "opengl"), (GL_OPENGL_UNLIT_SHADER_EXT,
                                                              "constant")):
            self.instances[sid] = Instance(sid, self.functions[name], defining=False)
        for i in range(GL_MAX_LIGHTS):
            lt = Light(GL_LIGHT0 + i, self.functions["opengl_light"])
            if i == 0:
                lt.uniforms.update(gl_diffuse=(1.0, 1.0, 1.0), gl_specular=(1.0, 1.0, 1.0))
            self.lights[GL_LIGHT0 + i] = lt

    # -- loading and instances ----------------------------------------
    def glLoadExtensionCodeEXT(self, code: str) -> list:
        """Load (compile) the shaders of ``code``; returns their names."""
        self._outside_begin("glLoadExtensionCodeEXT")
        text, filename = resolve_source(code)
        funcs = _functions(text, filename)
        for f in funcs:
            self.functions[f.name] = f
        return [f.name for f in funcs]

    def _function(self, call: str, name: str, kind: str):
        f = self.functions.get(name)
        if f is None:
            raise GLError(call, name, f"is not a loaded function (loaded: "
                          f"{', '.join(sorted(self.functions))}; load it with "
                          f"glLoadExtensionCodeEXT)")
        if f.kind != kind:
            other = "glNewLightEXT" if f.kind == "light" else "glNewShaderEXT"
            raise GLError(call, name, f"is a {f.kind}; create it with {other}")
        return f

    def glNewShaderEXT(self, function: str) -> int:
        """Start a new instance of surface ``function``; returns its shader ID."""
        self._outside_begin("glNewShaderEXT")
        if self.defining is not None:
            raise GLError("glNewShaderEXT", function, f"called while instance "
                          f"{self.defining.shader_id} is being defined (call glEndShaderEXT)")
        f = self._function("glNewShaderEXT", function, "surface")
        sid = self._next_shader
        if sid > 0xFFFF:
            raise GLError("glNewShaderEXT", function, "no shader IDs left (2 bytes)")
        self._next_shader += 1
        self.defining = Instance(sid, f)
        self.instances[sid] = self.defining
        return sid

    def _param_name(self, call: str, pname) -> list:
        if isinstance(pname, str):
            return [pname]
        names = MATERIAL_PARAMETERS.get(pname)
        if names is None:
            raise GLError(call, pname, "is neither a parameter name nor an OpenGL material "
                          "name (GL_AMBIENT, GL_DIFFUSE, ...)")
        return list(names)

    def glShaderParameterBindingEXT(self, param, binding: int) -> None:
        if self.defining is None:
            raise GLError("glShaderParameterBindingEXT", param,
                          "called outside glNewShaderEXT / glEndShaderEXT")
        for name in self._param_name("glShaderParameterBindingEXT", param):
            self.defining.bind(name, binding)

    def glEndShaderEXT(self) -> None:
        if self.defining is None:
            raise GLError("glEndShaderEXT", None, "without glNewShaderEXT")
        inst = self.defining
        inst.layout                        # the map: raises for what the machine lacks
        inst.defining = False
        self.defining = None

    def glBoundMaterialEXT(self, face, pname, value) -> None:
        """Set a bound parameter value of the instance being defined (or the
        current one); see the module doc."""
        self._face("glBoundMaterialEXT", face)
        inst = self.defining or self.instances[self.current_shader]
        for name in self._param_name("glBoundMaterialEXT", pname):
            p = inst.function.params.get(name)
            if p is None:
                raise GLError("glBoundMaterialEXT", name, f"is not a parameter of "
                              f"{inst.name} (shader ID {inst.shader_id}); its parameters: "
                              f"{', '.join(inst.function.params)}")
            if not p.uniform and inst.bindings.get(name) != GL_BOUND_MATERIAL_EXT:
                if not inst.defining or inst.bindings.get(name) == GL_MATERIAL_EXT:
                    raise GLError("glBoundMaterialEXT", name, f"is a varying parameter of "
                                  f"{inst.name} bound GL_MATERIAL_EXT (bind it with "
                                  f"glShaderParameterBindingEXT before glEndShaderEXT)")
                inst.bind(name, GL_BOUND_MATERIAL_EXT)
            inst.bound[name] = check_value("glBoundMaterialEXT", inst.function, name, value,
                                           rgba=pname in RGBA_NAMES)

    def glShaderEXT(self, shader_id: int) -> None:
        """Primitives drawn from now on use instance ``shader_id``."""
        self._outside_begin("glShaderEXT")
        inst = self.instances.get(shader_id)
        if inst is None:
            raise GLError("glShaderEXT", shader_id, f"is not a shader ID (defined: "
                          f"{', '.join(map(str, sorted(self.instances)))})")
        if inst.defining:
            raise GLError("glShaderEXT", shader_id, "is still being defined (call "
                          "glEndShaderEXT first)")
        self.current_shader = shader_id

    def glNewLightEXT(self, function: str) -> int:
        """A new light ID using light function ``function`` (disabled)."""
        self._outside_begin("glNewLightEXT")
        f = self._function("glNewLightEXT", function, "light")
        lid = self._next_light
        self._next_light += 1
        self.lights[lid] = Light(lid, f)
        return lid

    # -- materials ----------------------------------------------------
    def _face(self, call: str, face) -> None:
        if face == GL_BACK:
            raise GLError(call, "GL_BACK", "back-face materials are not modelled (one-sided "
                          "lighting); use GL_FRONT or GL_FRONT_AND_BACK")
        if face not in (GL_FRONT, GL_FRONT_AND_BACK):
            raise GLError(call, face, "expected GL_FRONT or GL_FRONT_AND_BACK")

    def _set_material(self, call: str, names: list, value, rgba: bool) -> None:
        new = dict(self.material)
        for name in names:
            owners = [f for f in self.functions.values()
                      if f.kind == "surface" and name in f.params]
            if not owners:
                raise GLError(call, name, "is not a parameter of any loaded surface")
            varying = [f for f in owners if not f.params[name].uniform]
            if not varying:
                raise GLError(call, name, f"is uniform in {', '.join(f.name for f in owners)}: "
                              f"set it per instance with glBoundMaterialEXT")
            values = {check_value(call, f, name, value, rgba) for f in varying}
            if len(values) != 1:
                raise GLError(call, name, "has different sizes in the loaded surfaces "
                              f"{', '.join(f.name for f in varying)}")
            new[name] = values.pop()
        self.material = new

    def glMaterialfv(self, face, pname, params) -> None:
        """Set material parameter(s) ``pname`` (an OpenGL name or any name)."""
        self._face("glMaterialfv", face)
        self._set_material("glMaterialfv", self._param_name("glMaterialfv", pname),
                           params, pname in RGBA_NAMES)

    def glMaterialf(self, face, pname, param) -> None:
        self._face("glMaterialf", face)
        self._set_material("glMaterialf", self._param_name("glMaterialf", pname),
                           [param], False)

    glMaterialiv = glMaterialfv
    glMateriali = glMaterialf

    def glColorMaterial(self, face, mode) -> None:
        self._face("glColorMaterial", face)
        if mode not in MATERIAL_PARAMETERS or mode == 0x1601:
            raise GLError("glColorMaterial", mode, "expected GL_AMBIENT, GL_DIFFUSE, "
                          "GL_SPECULAR, GL_EMISSION or GL_AMBIENT_AND_DIFFUSE")
        self.color_material = mode

    def glLightModelfv(self, pname, params) -> None:
        if pname != GL_LIGHT_MODEL_AMBIENT:
            raise GLError("glLightModelfv", pname, "only GL_LIGHT_MODEL_AMBIENT is modelled "
                          "(an infinite viewer and one-sided lighting are built in)")
        vals = [float(v) for v in params]
        if len(vals) not in (3, 4):
            raise GLError("glLightModelfv", "GL_LIGHT_MODEL_AMBIENT",
                          f"takes 3 or 4 values (RGBA), got {len(vals)}")
        self.gl_state["gl_light_model_ambient"] = tuple(vals[:3])

    # -- lights -------------------------------------------------------
    def _light(self, call: str, light) -> Light:
        lt = self.lights.get(light)
        if lt is None:
            raise GLError(call, light, f"is not a light ID (GL_LIGHT0..7 = {GL_LIGHT0}.."
                          f"{GL_LIGHT0 + 7}, or one from glNewLightEXT)")
        return lt

    def glLightfv(self, light, pname, params) -> None:
        """Set light ``light``'s parameter ``pname`` (OpenGL name or pfman name)."""
        lt = self._light("glLightfv", light)
        f = lt.function
        name = pname if isinstance(pname, str) else LIGHT_PARAMETERS.get(pname)
        if name is None or name not in f.params:
            known = ", ".join(f.params)
            raise GLError("glLightfv", pname, f"is not a parameter of light {f.name} "
                          f"(light ID {light}); its parameters: {known}")
        p = f.params[name]
        if p.output or not p.uniform:
            raise GLError("glLightfv", name, f"is {'an output' if p.output else 'varying'} in "
                          f"light {f.name}; only its uniform parameters can be set")
        mv = self.modelview
        if pname == GL_SPOT_CUTOFF:
            deg = float(np.asarray(params, dtype=float).reshape(-1)[0])
            if not (0 <= deg <= 90 or deg == 180):
                raise GLError("glLightfv", "GL_SPOT_CUTOFF", f"takes 0..90 or 180 degrees, "
                              f"got {deg}")
            lt.uniforms[name] = -1.0 if deg == 180 else hm.sin_cos_degrees(deg)[1]
            return
        value = check_value("glLightfv", f, name, params, rgba=pname in RGBA_NAMES)
        if pname == GL_POSITION:
            value = tuple(float(x) for x in hm.transform_points(mv, np.array([value]))[0])
        elif pname == GL_SPOT_DIRECTION or p.attribute == "transform_as_vector":
            value = tuple(float(x) for x in hm.transform_vectors3(hm.upper3(mv),
                                                                  np.array([value]))[0])
        elif p.attribute == "transform_as_point" and p.count == 3:
            h = hm.transform_points(mv, np.array([list(value) + [1.0]]))[0]
            value = tuple(float(h[i] / h[3]) for i in range(3))
        elif p.attribute == "transform_as_normal" and p.count == 3:
            nm = hm.normal_matrix(mv)
            if nm is None:
                raise GLError("glLightfv", name, "the modelview matrix is singular")
            value = tuple(float(x) for x in hm.transform_vectors3(nm, np.array([value]))[0])
        lt.uniforms[name] = value

    def glLightf(self, light, pname, param) -> None:
        self.glLightfv(light, pname, [param])

    # -- textures -----------------------------------------------------
    def glGenTextures(self, n: int = 1):
        ids = list(range(self._next_texture, self._next_texture + int(n)))
        self._next_texture += int(n)
        return ids[0] if n == 1 else ids

    def glBindTexture(self, target, texture: int) -> None:
        if target != GL_TEXTURE_2D:
            raise GLError("glBindTexture", target, "expected GL_TEXTURE_2D")
        self.bound_texture = int(texture)

    def glDeleteTextures(self, textures) -> None:
        for t in np.atleast_1d(textures):
            self.texture_objects.pop(int(t), None)

    @property
    def texture_bytes(self) -> int:
        return sum(b for _, b in self.texture_objects.values())

    def glTexImage2D(self, target, level, internalformat, width, height, border, format,
                     type, pixels) -> None:
        call = "glTexImage2D"
        self._outside_begin(call)
        if target != GL_TEXTURE_2D:
            raise GLError(call, target, "expected GL_TEXTURE_2D")
        if level != 0 or border != 0:
            raise GLError(call, (level, border), "only level 0 without border is modelled")
        if format not in FORMAT_CHANNELS or internalformat not in FORMAT_CHANNELS:
            raise GLError(call, format, "expected GL_RED, GL_LUMINANCE, GL_RGB or GL_RGBA")
        if type not in TYPE_BYTES:
            raise GLError(call, type, "expected GL_UNSIGNED_BYTE or GL_FLOAT")
        w, h, c = int(width), int(height), FORMAT_CHANNELS[format]
        if w < 1 or h < 1:
            raise GLError(call, (width, height), "needs a positive width and height")
        nbytes = w * h * FORMAT_CHANNELS[internalformat] * TYPE_BYTES[type]
        old = self.texture_objects.get(self.bound_texture, (None, 0))[1]
        if self.texture_bytes - old + nbytes > TEXTURE_MEMORY_BYTES:
            raise GLError(call, (width, height), f"texture memory exceeded: this image needs "
                          f"{nbytes} bytes, {self.texture_bytes - old} of "
                          f"{TEXTURE_MEMORY_BYTES} (64 MB) are in use")
        dtype = np.uint8 if type == GL_UNSIGNED_BYTE else np.float32
        data = np.frombuffer(pixels, dtype=dtype) if isinstance(pixels, (bytes, bytearray)) \
            else np.asarray(pixels, dtype=dtype)
        if data.size != w * h * c:
            raise GLError(call, "pixels", f"has {data.size} values, expected {w}x{h}x{c}")
        img = data.reshape(h, w, c).astype(np.float64)
        if type == GL_UNSIGNED_BYTE:
            img = img / 255.0
        img = img[:, :, :FORMAT_CHANNELS[internalformat]]
        self.texture_objects[self.bound_texture] = (img[:, :, 0] if img.shape[2] == 1 else img,
                                                    nbytes)

    # -- checks at glFinish ---------------------------------------------
    def check_light_colours(self, shader_ids) -> None:
        """A surface that reads three light colours with a one-colour light raises."""
        enabled = [lt for lt in self.lights.values() if lt.enabled]
        for sid in shader_ids:
            inst = self.instances[sid]
            names = {n for n, *_ in inst.function.compiled.allocation.fixed}
            if not set(THREE_COLOURS) <= names:
                continue
            for lt in enabled:
                if not lt.function.three_colours:
                    raise GLError("glFinish", lt.name,
                                  f"(light ID {lt.light_id}) has one colour (Cl); surface "
                                  f"{inst.name} (shader ID {sid}) needs three (Cl, Cla, Cls: "
                                  f"an OpenGL light, seed 4.4)")

    def uniform_values(self, inst: Instance) -> dict:
        out = {}
        for name, p in inst.function.params.items():
            if not p.uniform:
                continue
            if name in inst.bound:
                out[name] = inst.bound[name]
            elif name in self.gl_state:
                out[name] = self.gl_state[name]
        return out

    def bound_varying(self, inst: Instance) -> dict:
        return {n: inst.bound.get(n, _default(inst.function.params[n]))
                for n, how in inst.sources().items() if how == "bound"}


def _default(p):
    if p.default is None:
        return 0.0
    if isinstance(p.default, tuple):
        return tuple(float(x) for x in p.default)
    return float(p.default)

