"""What the host knows about the frame when it generates a shader's streams.

Contract: an ``Environment`` is an immutable, hashable record of

* ``spaces``: coordinate systems, name -> 4x4 matrix (16 numbers, row by row)
  that takes a point given in that space to "current" space, RenderMan's
  row-vector convention (``p_current = p * M``).  "current" and "camera" are
  the same space (PRMan's convention); every space not given is the identity
  (so a region shaded with the default environment has one space, as before
  coordinate systems existed);
* ``options`` (RiOption / RiFormat / RiClipping values), ``attributes``
  (RiAttribute values) and ``renderer`` (rendererinfo) -- name -> value;
* ``textures``: name -> ``TextureInfo`` of what texture memory holds (the
  host loaded it, so it knows); ``textures_known``: the list is complete (a
  lookup in a map that is not there gives its fill value); when False (no
  region yet: ``pfman compile --emit stream``) every map is assumed present.

Generated code receives it as ``ENV`` (pfman.codegen) and asks it through the
functions of pfman.host: ``option``, ``attribute``, ``rendererinfo`` and
``textureinfo`` answer from it (what PixelFlow would: e.g. "Format" is the
frame size), ``transform`` and the spaced constructors use ``matrix``,
``random`` draws from ``rng`` (a fixed seed per generation: a regenerated
stream gives the same numbers).  The runtime caches streams per environment
(pfman.runtime ``Shader.streams(..., env=)``).

Defaults (``Environment()``): the seed's 1280x1024 frame (seed 6.1, "a
1280x1024 screen") with square pixels, RenderMan's default clipping range
(RI_EPSILON = 1e-10 to RI_INFINITY = 1e30), "ShadingRate" 1 (one shading
sample per sample), "Sides" 2, renderer "pfman".
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

IDENTITY = (1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0)

DEFAULT_OPTIONS = {
    "Format": (1280.0, 1024.0, 1.0),          # xres, yres, pixel aspect ratio
    "FrameAspectRatio": 1.25,
    "Clipping": (1e-10, 1e30),                # near, far (RI_EPSILON, RI_INFINITY)
    "DeviceResolution": (1280.0, 1024.0, 1.0),
    "PixelSamples": (1.0, 1.0),
}
DEFAULT_ATTRIBUTES = {"ShadingRate": 1.0, "Sides": 2.0, "identifier:name": ""}
RENDERER = {"renderer": "pfman", "version": (1.0, 0.0, 0.0, 0.0), "versionstring": "pfman 1.0"}


@dataclass(frozen=True)
class TextureInfo:
    """What ``textureinfo`` reports about one map in texture memory."""
    resolution: tuple            # (width, height)
    channels: int
    type: str = "texture"        # texture, shadow or environment
    viewingmatrix: tuple | None = None       # a shadow map's world -> light camera
    projectionmatrix: tuple | None = None    # a shadow map's world -> light NDC


def _items(mapping) -> tuple:
    out = []
    for k, v in sorted((mapping or {}).items()):
        if isinstance(v, (list, np.ndarray)):
            v = tuple(float(x) for x in np.asarray(v, dtype=float).reshape(-1))
        out.append((k, v))
    return tuple(out)


@dataclass(frozen=True)
class Environment:
    spaces: tuple = ()
    options: tuple = ()
    attributes: tuple = ()
    textures: tuple = ()
    seed: int = 1998
    textures_known: bool = False      # True: ``textures`` is all that texture memory holds
    _lookups: dict = field(default_factory=dict, compare=False, hash=False, repr=False)

    @classmethod
    def make(cls, spaces=None, options=None, attributes=None, textures=None, seed: int = 1998):
        """An environment from dicts (matrices as 16 numbers or 4x4 arrays)."""
        infos = {k: (v if isinstance(v, TextureInfo) else texture_info(v))
                 for k, v in (textures or {}).items()}
        return cls(_items(spaces), _items(options), _items(attributes),
                   tuple(sorted(infos.items())), seed, textures is not None)

    def with_textures(self, textures: dict) -> "Environment":
        """This environment with the ``TextureInfo`` of ``textures`` (name ->
        image: a numpy array (h, w[, c]) or a map object with ``.info()``)."""
        infos = dict(self.textures)
        for name, image in textures.items():
            infos[name] = texture_info(image)
        return Environment(self.spaces, self.options, self.attributes,
                           tuple(sorted(infos.items())), self.seed, True)

    def _table(self, which: str) -> dict:
        table = self._lookups.get(which)
        if table is None:
            table = self._lookups[which] = dict(getattr(self, which))
        return table

    def matrix(self, space: str) -> tuple:
        """The matrix from ``space`` to current (16 floats, row by row)."""
        if space in ("current", "camera"):
            return IDENTITY
        m = self._table("spaces").get(space)
        return IDENTITY if m is None else tuple(float(x) for x in m)

    def option(self, name: str):
        return self._table("options").get(name, DEFAULT_OPTIONS.get(name))

    def attribute(self, name: str):
        return self._table("attributes").get(name, DEFAULT_ATTRIBUTES.get(name))

    def rendererinfo(self, name: str):
        return RENDERER.get(name)

    def textureinfo(self, texture: str, name: str):
        info = self._table("textures").get(texture)
        if info is None:
            return None
        if name == "resolution":
            return tuple(float(x) for x in info.resolution)
        if name == "channels":
            return float(info.channels)
        if name == "type":
            return info.type
        if name in ("viewingmatrix", "projectionmatrix"):
            return getattr(info, name)
        return None

    def has_texture(self, name: str) -> bool:
        return name in self._table("textures")


def texture_info(image) -> TextureInfo:
    """The TextureInfo of a texture-memory image (see ``with_textures``)."""
    if hasattr(image, "info"):                   # sim.maps.ShadowMap, EnvironmentMap
        return TextureInfo(**image.info())
    arr = np.asarray(image)
    channels = 1 if arr.ndim == 2 else int(arr.shape[2])
    return TextureInfo((int(arr.shape[1]), int(arr.shape[0])), channels)


DEFAULT = Environment()
