"""The shader stages around a surface, on one region: displacement before it,
volume (atmosphere) after it, imager on the final image.

PixelFlow shaded after visibility (deferred shading, seed 6.1.1): the
rendering nodes have already decided which sample of which surface each PE
holds, so every stage below changes what a sample *looks like*, never which
sample is visible.  The order on a region of samples (seed 7 says the other
RenderMan procedures "could be implemented on PixelFlow, but have not been"):

1. **displacement** -- once per region, on the samples' P and N (and s, t,
   dPdu, ...): its P and N replace the surface's for shading.  A displaced P
   moves what the surface and its lights compute with (``illuminance`` hands
   the lights the displaced P), not the sample's place in the image: the
   depth used for composition was computed from the undisplaced geometry.
2. **surface** with its lights (``pfman.runtime.Shader.run``).
3. **volume** -- per sample after the surface: Ci and Oi come in as the
   surface left them, with the sample's P and I (the eye-to-P ray; E is the
   eye).
4. **imager** -- once per pixel of the final image (after the samples are
   blended into pixels): Ci, Oi and alpha of the pixel, P its raster position
   (x + 1/2, y + 1/2, 0).  The frame buffer runs it on regions of the final
   image (``imager_inputs``).

Hand-over between stages costs no PE cycles: the values a stage writes are
where the next one reads them (as a light's Cl and L reach a surface through
the communication area, seed 6.1.5.1); the runtime models that placement by
reading the outputs through the host's view of pixel memory and loading them
as the next stage's inputs, bit for bit.

Contract:

* ``Shader.run(region, uniforms, (), inputs)`` runs a displacement, volume or
  imager ``pfman.runtime.Shader`` on ``region`` through ``run_alone(shader,
  region, uniforms, inputs, result)``, which fills the ``RunResult``: ``inputs``
  are its standard parameters and varying parameters (name -> per lane
  numbers), ``outputs`` what it writes (P and N; Ci and Oi; Ci, Oi and alpha).
* ``shade(region, surface, lights=(), inputs=None, displacement=None,
  volume=None, engine=None, env=None)`` -> ``RunResult``: stages 1-3 on one region;
  ``surface``, ``displacement`` and ``volume`` are ``(Shader, uniforms)``
  (uniforms may be None); ``parts`` lists every stage's cycles (the
  displacement's and volume's prefixed), ``outputs`` are the final Ci and Oi
  (plus the displaced P and N when there is a displacement).
* ``imager_inputs(region, image, origin=(0, 0))``: the imager's inputs for the
  region of the final image whose top-left pixel is ``origin``: ``image`` has
  Ci, Oi (per lane triples) and alpha (per lane).
* ``sample_inputs(shader, region, inputs)``: what ``pfman.runtime.region_cost``
  gives a stage run alone: the sample surface ``inputs`` (P, N, s, t...) it
  reads, with Ci = 0.5, Oi = 1 for a volume and an imager's raster P, alpha 1.
"""
from __future__ import annotations

import numpy as np

import fixedfloat as ff

#: The kinds run_alone runs.
ALONE_KINDS = ("displacement", "volume", "imager")


def run_alone(shader, region, uniforms, inputs, result, env=None):
    """One displacement, volume or imager shader on ``region`` into ``result``
    (a ``pfman.runtime.RunResult``; module doc) in the frame ``env``."""
    if shader.kind not in ALONE_KINDS:
        raise TypeError(f"run_alone runs displacement, volume and imager shaders; {shader.name} is "
                        f"a {shader.kind} (run a surface with Shader.run, a light with a surface)")
    shader.load_inputs(region, inputs, uniforms)
    for name, part in shader.streams(uniforms, env=env):
        result.parts.append((name, shader.run_stream(part, region).total))
    result.outputs = shader.read_outputs(region)
    return result


def _check_kind(item, kind: str):
    shader, uniforms = item if isinstance(item, tuple) else (item, None)
    if shader.kind != kind:
        raise TypeError(f"expected a {kind} shader, got {shader.kind} {shader.name}")
    return shader, uniforms


def shade(region, surface, lights=(), inputs=None, displacement=None, volume=None, engine=None,
          env=None):
    """Displacement, surface (with its lights) and volume on one region (module
    doc), in the frame ``env`` (pfman.environment)."""
    if engine is not None:
        with ff.engine(engine):
            return shade(region, surface, lights, inputs, displacement, volume, env=env)
    inputs = dict(inputs or {})
    parts, outputs = [], {}
    if displacement is not None:
        shader, uniforms = _check_kind(displacement, "displacement")
        moved = shader.run(region, uniforms, (), _inputs_for(shader, inputs), env=env)
        parts += [(f"displacement {shader.name}: {n}", c) for n, c in moved.parts]
        for name in ("P", "N"):
            if name in moved.outputs:
                inputs[name] = outputs[name] = moved.outputs[name]
    shader, uniforms = _check_kind(surface, "surface")
    result = shader.run(region, uniforms, lights, _inputs_for(shader, inputs, keep=("P",)), env=env)
    parts += result.parts
    outputs.update({k: result.outputs[k] for k in ("Ci", "Oi") if k in result.outputs})
    if volume is not None:
        vshader, vuniforms = _check_kind(volume, "volume")
        vin = dict(inputs)
        for name in ("Ci", "Oi"):
            vin[name] = outputs.get(name, np.zeros((region.lanes, 3)))
        seen = vshader.run(region, vuniforms, (), _inputs_for(vshader, vin), env=env)
        parts += [(f"volume {vshader.name}: {n}", c) for n, c in seen.parts]
        outputs.update({k: seen.outputs[k] for k in ("Ci", "Oi") if k in seen.outputs})
    result.parts, result.outputs = parts, outputs
    return result


def _inputs_for(shader, inputs: dict, keep=()) -> dict:
    """The entries of ``inputs`` that ``shader`` reads: its fixed-area
    standard parameters and varying parameters (the rest of RenderMan's
    standard parameters are dropped; ``keep`` names are kept anyway)."""
    reads = {name for name, _, _, _ in shader.allocation.fixed}
    return {k: v for k, v in inputs.items() if k in reads or k in keep}


def imager_inputs(region, image: dict, origin=(0, 0)) -> dict:
    """Ci, Oi, alpha of ``image`` and P = the raster position of each lane's
    pixel (x + 1/2, y + 1/2, 0) for the region whose top-left pixel is ``origin``."""
    x, y = region.pixel_xy()
    P = np.stack([x + origin[0] + 0.5, y + origin[1] + 0.5, np.zeros(region.lanes)], axis=-1)
    out = {"P": P}
    for name in ("Ci", "Oi", "alpha"):
        if name in image:
            out[name] = image[name]
    return out


def sample_inputs(shader, region, inputs: dict) -> dict:
    """The inputs ``region_cost`` runs a stage with (module doc)."""
    out = dict(inputs)
    if shader.kind in ("volume", "imager"):
        out["Ci"] = np.full((region.lanes, 3), 0.5)
        out["Oi"] = np.ones((region.lanes, 3))
    if shader.kind == "imager":
        out.update(imager_inputs(region, {"alpha": np.ones(region.lanes)}))
    return _inputs_for(shader, out)
