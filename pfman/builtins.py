"""Built-in function signatures known to the checker.

Contract: `BUILTINS` maps a name to a `Builtin` with one or more `Overload`s.
The checker picks the first overload whose parameter kinds accept the
arguments.  Later issues implement these functions (mathlib for the math,
the back end for the shading models); this module only states their types.

Parameter kinds:
  "float"  numeric scalar (a fixed-point argument is converted to float)
  "num"    numeric scalar or array; all "num" arguments of a call must have the
           same shape or be scalars (componentwise, scalars broadcast)
  "triple" a 3-element numeric array (color, point, vector, normal, float[3]...)
  "matrix" a matrix
  "string" a string (texture or coordinate-space name)
  "var"    a variable the call writes (an output argument: setcomp's first,
           option's second...); its type is checked by the built-in's rule
  "any"    any value (printf's and format's arguments)
Result kinds:
  "float", "color", "point", "vector", "normal", "matrix", "string", "void"
               fixed result types
  "same"       the unified type of the "num" arguments; fixed-point is kept and
               its format comes from pfman.widths.builtin_info
  "same_float" the unified shape of the "num" arguments, as float
  "unit_arg0"  the type of argument 0 (a triple, its attribute kept) marked `unit`
  "arg0"       the type of argument 0
  "derivative" the type of argument 0 as float, a point becoming a vector
               (Du(P) is a vector; Du(color) a color)
  "context"    float, or a 3-element array when the context asks for one
               (`color noise(P)`, `color c = texture("x")`) -- RenderMan's rule

``special`` names the rule of pfman.check_builtins for a built-in whose
arguments are more than a list of kinds (texture options and channels, the
spline bases, output arguments, host-only strings); ``prelude`` marks the
built-ins written in the shading language itself (pfman.prelude): they cost
what their operations cost.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Overload:
    params: tuple[str, ...]
    result: str
    variadic: bool = False   # the last parameter kind may repeat


@dataclass(frozen=True)
class Builtin:
    name: str
    overloads: tuple[Overload, ...]
    always_varying: bool = False       # result differs per pixel even for uniform args
    surface_only: bool = False         # contains an implicit loop over the lights
    implicit_globals: tuple[str, ...] = ()   # standard parameters read implicitly
    keeps_fixed: bool = False          # fixed-point arguments stay fixed (see widths)
    special: str | None = None         # pfman.check_builtins rule (see module doc)
    prelude: bool = False              # written in the shading language (pfman.prelude)

    def describe_overloads(self) -> str:
        def one(overload: Overload) -> str:
            params = list(overload.params)
            if overload.variadic:
                params.append("...")
            return f"{self.name}({', '.join(params)})"
        return ", ".join(one(o) for o in self.overloads)


def _b(name, *overloads, **flags) -> Builtin:
    return Builtin(name, tuple(Overload(*o) if isinstance(o, tuple) else o for o in overloads), **flags)


_F1 = (("float",), "float")
_F2 = (("float", "float"), "float")

_TABLE = [
    # math (seed 6.1.4; implemented in mathlib)
    _b("sin", _F1), _b("cos", _F1), _b("tan", _F1),
    _b("asin", _F1), _b("acos", _F1),
    _b("atan", _F1, _F2), _b("atan2", _F2),
    _b("exp", _F1), _b("exp2", _F1),
    _b("log", _F1, _F2), _b("log2", _F1),
    _b("pow", _F2, (("num", "float"), "same_float")), _b("sqrt", _F1),
    _b("inversesqrt", _F1, prelude=True), _b("round", _F1, prelude=True),
    _b("radians", _F1), _b("degrees", _F1),
    # generic numeric, fixed-point preserving
    _b("abs", (("num",), "same"), keeps_fixed=True),
    _b("sign", (("num",), "same"), keeps_fixed=True),
    _b("floor", (("num",), "same"), keeps_fixed=True),
    _b("ceil", (("num",), "same"), keeps_fixed=True),
    _b("mod", (("num", "num"), "same"), keeps_fixed=True),
    _b("min", Overload(("num", "num"), "same", variadic=True), keeps_fixed=True),
    _b("max", Overload(("num", "num"), "same", variadic=True), keeps_fixed=True),
    _b("clamp", (("num", "num", "num"), "same"), keeps_fixed=True),
    _b("mix", (("num", "num", "float"), "same_float"), (("num", "num", "num"), "same_float")),
    _b("step", (("float", "float"), "float")),
    _b("smoothstep", (("float", "float", "float"), "float")),
    # noise, 1-3 D (a point counts as 3 D); cellnoise: constant in each unit cell
    _b("noise", (("float",), "context"), (("float", "float"), "context"),
       (("triple",), "context"), (("triple", "float"), "context")),
    _b("cellnoise", (("float",), "context"), (("float", "float"), "context"),
       (("triple",), "context"), (("triple", "float"), "context")),
    _b("random", ((), "context"), special="random"),
    _b("spline", Overload(("float", "num", "num", "num", "num"), "same_float", variadic=True),
       special="spline"),
    # derivatives: differences between neighbouring samples of the region (pfman.neighbours)
    _b("Du", (("num",), "derivative"), special="derivative"),
    _b("Dv", (("num",), "derivative"), special="derivative"),
    _b("Deriv", (("num", "float"), "derivative"), prelude=True),
    _b("area", (("triple",), "float"), prelude=True),
    _b("calculatenormal", (("triple",), "normal"), prelude=True),
    _b("filterstep", (("float", "float"), "float"), (("float", "float", "float"), "float"),
       special="filterstep", prelude=True),
    # geometry
    _b("length", (("triple",), "float")),
    _b("normalize", (("triple",), "unit_arg0")),
    _b("distance", (("triple", "triple"), "float")),
    _b("faceforward", (("triple", "triple"), "arg0"), (("triple", "triple", "triple"), "arg0")),
    _b("reflect", (("triple", "triple"), "vector")),
    *(_b(name, (("string", "triple"), result), (("string", "string", "triple"), result),
         (("matrix", "triple"), result), (("string", "matrix", "triple"), result))
      for name, result in (("transform", "point"), ("vtransform", "vector"), ("ntransform", "normal"))),
    _b("xcomp", (("triple",), "float")), _b("ycomp", (("triple",), "float")),
    _b("zcomp", (("triple",), "float")),
    _b("comp", (("triple", "float"), "float"), (("matrix", "float", "float"), "float")),
    _b("setcomp", (("var", "float", "float"), "void"), (("var", "float", "float", "float"), "void"),
       special="setcomp"),
    *(_b(name, (("var", "float"), "void"), special="setcomp")
      for name in ("setxcomp", "setycomp", "setzcomp")),
    _b("ptlined", (("triple", "triple", "triple"), "float"), prelude=True),
    _b("refract", (("triple", "triple", "float"), "vector"), prelude=True),
    _b("fresnel", (("triple", "triple", "float", "var", "var"), "void"),
       (("triple", "triple", "float", "var", "var", "var", "var"), "void"), prelude=True),
    _b("depth", (("triple",), "float"), prelude=True),
    _b("ctransform", (("string", "triple"), "color"), (("string", "string", "triple"), "color"),
       prelude=True),
    # matrices (host values: pfman.host)
    _b("determinant", (("matrix",), "float")),
    _b("translate", (("matrix", "triple"), "matrix")),
    _b("rotate", (("matrix", "float", "triple"), "matrix")),
    _b("scale", (("matrix", "triple"), "matrix")),
    # strings and queries: uniform, on the host
    _b("concat", Overload(("string", "string"), "string", variadic=True), special="strings"),
    _b("format", (("string",), "string"), Overload(("string", "any"), "string", variadic=True),
       special="strings"),
    _b("match", (("string", "string"), "float"), special="strings"),
    _b("printf", (("string",), "void"), Overload(("string", "any"), "void", variadic=True),
       special="strings"),
    *(_b(name, (("string", "var"), "float"), special="query")
      for name in ("option", "attribute", "rendererinfo")),
    _b("textureinfo", (("string", "string", "var"), "float"), special="query"),
    _b("arraylength", (("any",), "float"), special="arraylength"),
    # RenderMan's resizable arrays, sized at compile time (pfman.check_builtins)
    _b("push", (("var", "any"), "void"), special="resizable"),
    _b("pop", (("var",), "float"), special="resizable"),
    _b("resize", (("var", "float"), "void"), special="resizable"),
    _b("reserve", (("var", "float"), "void"), special="resizable"),
    # shading models: each hides a loop over the lights (an implicit illuminance)
    _b("ambient", ((), "color"), always_varying=True, surface_only=True, implicit_globals=("Cl",)),
    _b("diffuse", (("triple",), "color"), always_varying=True, surface_only=True,
       implicit_globals=("P", "L", "Cl")),
    _b("specular", (("triple", "triple", "float"), "color"), always_varying=True, surface_only=True,
       implicit_globals=("P", "L", "Cl")),
    _b("phong", (("triple", "triple", "float"), "color"), always_varying=True, surface_only=True,
       implicit_globals=("P", "L", "Cl")),
    # texture(name), texture(name, s, t), texture(name, s1,t1, s2,t2, s3,t3, s4,t4);
    # each may end with ("option", value) pairs, and name may be map[channel]
    _b("texture", (("string",), "context"), (("string", "float", "float"), "context"),
       (("string",) + ("float",) * 8, "context"),
       always_varying=True, implicit_globals=("s", "t"), special="texture"),
    _b("environment", (("string", "triple"), "context"), always_varying=True, special="texture"),
    _b("shadow", (("string", "triple"), "context"), always_varying=True, special="texture"),
]

BUILTINS: dict[str, Builtin] = {builtin.name: builtin for builtin in _TABLE}

#: Built-ins a shader's own function of the same name replaces: the
#: RenderMan ones pfman took on for compatibility with existing shaders,
#: which often define their own versions of them.
SHADOWABLE = frozenset({"inversesqrt", "round", "cellnoise", "random", "spline", "Du", "Dv", "Deriv",
                        "area", "calculatenormal", "filterstep", "setcomp", "setxcomp", "setycomp",
                        "setzcomp", "ptlined", "refract", "fresnel", "depth", "ctransform",
                        "determinant", "translate", "rotate", "scale", "concat", "format", "match",
                        "printf", "option", "attribute", "rendererinfo", "textureinfo", "arraylength",
                        "environment", "shadow", "push", "pop", "resize", "reserve"})


# ---------------------------------------------------------------------------
# RenderMan built-ins that pfman refuses, and the rest of the RenderMan list.

_RAYS = ("PixelFlow shades only the samples the rendering nodes found visible in each "
         "region (seed 6.1.1); there is no scene to send rays into")
#: name -> why PixelFlow cannot run it (one clear error, pfman.checker).
UNAVAILABLE = {
    **{name: f"ray tracing is not available on PixelFlow: {name}(): {_RAYS}"
       for name in ("trace", "transmission", "visibility", "occlusion", "indirectdiffuse",
                    "rayinfo", "isshadowray", "raylevel", "raydepth", "subsurface",
                    "photonmap", "caustic", "irradiancecache", "areashadow")},
    "gather": f"ray tracing is not available on PixelFlow: gather: {_RAYS}",
    "bake": "bake() is not available on PixelFlow: a shader cannot write files",
    "bake3d": "bake3d() is not available on PixelFlow: a shader cannot write files",
    "texture3d": "texture3d() is not available on PixelFlow: it reads point clouds, which "
                 "texture memory does not hold",
    "surface": "surface() (reading the surface shader's variables) is not available on PixelFlow: "
               "shaders of one sample pass values only through their outputs",
    "displacement": "displacement() (reading the displacement shader's variables) is not available "
                    "on PixelFlow: shaders of one sample pass values only through their outputs",
    "atmosphere": "atmosphere() (reading the volume shader's variables) is not available on "
                  "PixelFlow: shaders of one sample pass values only through their outputs",
    "lightsource": "lightsource() (reading a light's variables) is not available on PixelFlow: "
                   "lights hand the surfaces only L and Cl (seed 6.1.5.1)",
    "incident": "incident() is not available on PixelFlow: there are no rays",
    "opposite": "opposite() is not available on PixelFlow: there are no rays",
}

#: Every built-in function of the RenderMan Shading Language (RI 3.2 and the
#: common later additions), so that a missing one is named as such.
RENDERMAN_BUILTINS = frozenset("""
radians degrees sin asin cos acos tan atan pow exp sqrt inversesqrt log log2 exp2 mod abs sign
min max clamp mix floor ceil round step smoothstep filterstep spline Du Dv Deriv random noise
pnoise cellnoise xcomp ycomp zcomp setxcomp setycomp setzcomp length normalize distance
ptlined rotate area faceforward reflect refract fresnel transform vtransform ntransform depth
calculatenormal comp setcomp ctransform determinant translate scale concat printf format match
ambient diffuse specular specularbrdf phong texture environment shadow bump textureinfo inverse
attribute option rendererinfo arraylength push pop resize reserve filterwidth
""".split()) | frozenset(UNAVAILABLE)


def unavailable_reason(name: str) -> str:
    """The error for a RenderMan feature PixelFlow cannot run."""
    return UNAVAILABLE[name]
