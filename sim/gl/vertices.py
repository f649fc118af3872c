"""Primitives: glBegin / glVertex / glEnd and the current vertex attributes.

At ``glEnd`` the host does the geometry work of a rendering node (seed 5.1):
vertices transformed by the modelview and projection matrices, the
primitive split into triangles (GL_TRIANGLES, GL_TRIANGLE_STRIP with
alternating order so every triangle keeps the strip's winding,
GL_TRIANGLE_FAN, GL_QUADS and GL_QUAD_STRIP as two triangles per quad,
GL_POLYGON as a fan; an incomplete primitive is ignored, as in OpenGL),
clipped, projected to window coordinates, snapped (sim.raster), culled
(glCullFace / glFrontFace when GL_CULL_FACE is enabled; triangles of zero
area after snapping are dropped), numbered in submission order and given a
rendering node (sim.rendering_node.assign_nodes).

Each vertex carries the values of the transfer-map fields of the instance it
is drawn with (the current shader at glBegin; the OpenGL shader draws with
its unlit twin while GL_LIGHTING is disabled), in eye space -- the space every
shader computes in (pfman's transform calls are identities):

* N = the inverse transpose of the modelview's 3x3 times glNormal (seed 3.1);
* Cs = glColor's RGB, Os = its alpha (glColor3f: 1) on all three channels;
* s, t = the texture matrix times (glTexCoord s, t, r, q), divided by q;
  u, v = glTexCoord's s and t as given;
* Ng = (P1 - P0) x (P2 - P0) of the triangle's eye-space corners (toward the
  viewer for a front face); dPdu, dPdv = the derivatives of P in (u, v) over
  the triangle (zero when u, v are degenerate) -- constant per triangle;
* any other field: the glMaterial value current at the vertex, or the
  parameter's default, transformed by its attribute (point: the modelview,
  vector: its 3x3, normal: the inverse transpose, texture: the texture
  matrix on (x, y, 0, 1)).

P and I are not among them: the shading nodes rebuild the surface position
from the depth every sample carries anyway (seed 6.1.5.2), so they cost no
composition bandwidth (sim.shading_node, "pre-shade").
"""
from __future__ import annotations

import numpy as np

from .. import raster
from ..rendering_node import assign_nodes
from . import hostmath as hm
from .constants import (GL_BACK, GL_CCW, GL_COLOR_MATERIAL, GL_CULL_FACE, GL_FRONT,
                        GL_FRONT_AND_BACK, GL_LIGHTING, GL_OPENGL_SHADER_EXT,
                        GL_OPENGL_UNLIT_SHADER_EXT, GL_POLYGON, GL_QUAD_STRIP, GL_QUADS,
                        GL_TRIANGLE_FAN, GL_TRIANGLE_STRIP, GL_TRIANGLES, MATERIAL_PARAMETERS)
from .errors import GLError

PRIMITIVES = {GL_TRIANGLES: "GL_TRIANGLES", GL_TRIANGLE_STRIP: "GL_TRIANGLE_STRIP",
              GL_TRIANGLE_FAN: "GL_TRIANGLE_FAN", GL_QUADS: "GL_QUADS",
              GL_QUAD_STRIP: "GL_QUAD_STRIP", GL_POLYGON: "GL_POLYGON"}
PER_TRIANGLE = ("Ng", "dPdu", "dPdv")


def _numbers(call: str, values, n_min: int, n_max: int) -> list:
    try:
        out = [float(v) for v in values]
    except (TypeError, ValueError):
        raise GLError(call, values, f"expects {n_min}..{n_max} numbers") from None
    if not n_min <= len(out) <= n_max:
        raise GLError(call, values, f"expects {n_min}..{n_max} numbers, got {len(out)}")
    if not all(np.isfinite(out)):
        raise GLError(call, values, "expects finite numbers")
    return out


def triangle_indices(mode: int, n: int) -> list:
    """Vertex index triples of a primitive of ``n`` vertices (module doc)."""
    if mode == GL_TRIANGLES:
        return [(3 * i, 3 * i + 1, 3 * i + 2) for i in range(n // 3)]
    if mode == GL_TRIANGLE_STRIP:
        return [(i, i + 1, i + 2) if i % 2 == 0 else (i + 1, i, i + 2) for i in range(n - 2)]
    if mode in (GL_TRIANGLE_FAN, GL_POLYGON):
        return [(0, i, i + 1) for i in range(1, n - 1)]
    if mode == GL_QUADS:
        return [t for q in range(n // 4) for t in ((4 * q, 4 * q + 1, 4 * q + 2),
                                                   (4 * q, 4 * q + 2, 4 * q + 3))]
    if mode == GL_QUAD_STRIP:
        return [t for i in range((n - 2) // 2) for t in ((2 * i, 2 * i + 1, 2 * i + 3),
                                                         (2 * i, 2 * i + 3, 2 * i + 2))]
    raise ValueError(mode)


def _cross(a, b):
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1)


class VertexState:
    """Mixin: current attributes, glBegin / glEnd, triangle set-up (module doc)."""

    def _init_vertices(self) -> None:
        self.normal = (0.0, 0.0, 1.0)
        self.color = (1.0, 1.0, 1.0, 1.0)
        self.texcoord = (0.0, 0.0, 0.0, 1.0)
        self._begin = None
        self.batches: list = []
        self._seq = 0
        self._normal_matrices: dict = {}

    # -- attributes ---------------------------------------------------
    def glNormal3f(self, x, y, z) -> None:
        self.normal = tuple(_numbers("glNormal3f", (x, y, z), 3, 3))

    def glNormal3fv(self, v) -> None:
        self.normal = tuple(_numbers("glNormal3fv", v, 3, 3))

    def glColor3f(self, r, g, b) -> None:
        self._set_color("glColor3f", (r, g, b, 1.0))

    def glColor4f(self, r, g, b, a) -> None:
        self._set_color("glColor4f", (r, g, b, a))

    def glColor3fv(self, v) -> None:
        self._set_color("glColor3fv", list(_numbers("glColor3fv", v, 3, 3)) + [1.0])

    def glColor4fv(self, v) -> None:
        self._set_color("glColor4fv", v)

    def _set_color(self, call: str, rgba) -> None:
        self.color = tuple(_numbers(call, rgba, 4, 4))
        if self.enabled(GL_COLOR_MATERIAL):
            self._set_material(call, list(MATERIAL_PARAMETERS[self.color_material]),
                               self.color[:3], True)

    def glTexCoord2f(self, s, t) -> None:
        self.texcoord = (*_numbers("glTexCoord2f", (s, t), 2, 2), 0.0, 1.0)

    def glTexCoord2fv(self, v) -> None:
        self.texcoord = (*_numbers("glTexCoord2fv", v, 2, 2), 0.0, 1.0)

    def glTexCoord4f(self, s, t, r, q) -> None:
        self.texcoord = tuple(_numbers("glTexCoord4f", (s, t, r, q), 4, 4))

    # -- primitives ---------------------------------------------------
    def glBegin(self, mode: int) -> None:
        if self._begin is not None:
            raise GLError("glBegin", mode, "called inside glBegin / glEnd")
        if mode not in PRIMITIVES:
            raise GLError("glBegin", mode, f"is not a primitive the machine draws (expected "
                          f"one of {', '.join(PRIMITIVES.values())}; points and lines are "
                          f"not modelled)")
        sid = self.current_shader
        if sid == GL_OPENGL_SHADER_EXT and not self.enabled(GL_LIGHTING):
            sid = GL_OPENGL_UNLIT_SHADER_EXT
        self._begin = (mode, sid, [])

    def glVertex3f(self, x, y, z) -> None:
        self._vertex("glVertex3f", (x, y, z, 1.0))

    def glVertex2f(self, x, y) -> None:
        self._vertex("glVertex2f", (x, y, 0.0, 1.0))

    def glVertex4f(self, x, y, z, w) -> None:
        self._vertex("glVertex4f", (x, y, z, w))

    def glVertex3fv(self, v) -> None:
        self._vertex("glVertex3fv", list(_numbers("glVertex3fv", v, 3, 3)) + [1.0])

    def _vertex(self, call: str, xyzw) -> None:
        if self._begin is None:
            raise GLError(call, tuple(xyzw[:3]), "called outside glBegin / glEnd")
        p = tuple(_numbers(call, xyzw, 4, 4))
        self._begin[2].append((p, self.normal, self.color, self.texcoord, self.material))

    def glEnd(self) -> None:
        if self._begin is None:
            raise GLError("glEnd", None, "without glBegin")
        mode, sid, verts = self._begin
        self._begin = None
        tris = triangle_indices(mode, len(verts))
        if tris:
            self._set_up(sid, verts, np.array(tris, dtype=np.int64))

    # -- set-up -------------------------------------------------------
    def _normal_matrix(self, mv):
        if mv not in self._normal_matrices:
            self._normal_matrices[mv] = hm.normal_matrix(mv)
        return self._normal_matrices[mv]

    def _vertex_field(self, inst, name: str, verts, eye) -> np.ndarray:
        mv = self.modelview
        if name == "N":
            nm = self._normal_matrix(mv)
            normals = np.array([v[1] for v in verts])
            return np.zeros_like(normals) if nm is None else hm.transform_vectors3(nm, normals)
        if name == "Cs":
            return np.array([v[2][:3] for v in verts])
        if name == "Os":
            return np.array([[v[2][3]] * 3 for v in verts])
        if name in ("s", "t", "u", "v"):
            tex = np.array([v[3] for v in verts])
            if name in ("u", "v"):
                return tex[:, :1] if name == "u" else tex[:, 1:2]
            st = hm.transform_points(self.texture_matrix, tex)
            k = 0 if name == "s" else 1
            return (st[:, k] / st[:, 3])[:, None]
        p = inst.function.params[name]
        from .ext import _default
        vals = np.array([np.broadcast_to(np.asarray(v[4].get(name, _default(p)), dtype=float),
                                         (p.count,)) for v in verts], dtype=np.float64)
        if p.attribute == "transform_as_point" and p.count == 3:
            h = hm.transform_points(mv, np.concatenate([vals, np.ones((len(vals), 1))], axis=1))
            return h[:, :3] / h[:, 3:4]
        if p.attribute == "transform_as_vector" and p.count == 3:
            return hm.transform_vectors3(hm.upper3(mv), vals)
        if p.attribute == "transform_as_normal" and p.count == 3:
            nm = self._normal_matrix(mv)
            return np.zeros_like(vals) if nm is None else hm.transform_vectors3(nm, vals)
        if p.attribute == "transform_as_texture" and p.count >= 2:
            full = np.zeros((len(vals), 4))
            full[:, 3] = 1.0
            full[:, :min(p.count, 3)] = vals[:, :min(p.count, 3)]
            h = hm.transform_points(self.texture_matrix, full)
            return h[:, :p.count] / h[:, 3:4]
        return vals

    def _triangle_field(self, name: str, eye3, uv, tris) -> np.ndarray:
        p0, p1, p2 = (eye3[tris[:, k]] for k in range(3))
        e1, e2 = p1 - p0, p2 - p0
        if name == "Ng":
            return _cross(e1, e2)
        du1, dv1 = uv[tris[:, 1], 0] - uv[tris[:, 0], 0], uv[tris[:, 1], 1] - uv[tris[:, 0], 1]
        du2, dv2 = uv[tris[:, 2], 0] - uv[tris[:, 0], 0], uv[tris[:, 2], 1] - uv[tris[:, 0], 1]
        det = du1 * dv2 - du2 * dv1
        safe = np.where(det == 0, 1.0, det)[:, None]
        if name == "dPdu":
            d = (dv2[:, None] * e1 - dv1[:, None] * e2) / safe
        else:
            d = (du1[:, None] * e2 - du2[:, None] * e1) / safe
        return np.where((det == 0)[:, None], 0.0, d)

    def _set_up(self, sid: int, verts, tris: np.ndarray) -> None:
        inst = self.instances[sid]
        depth_pass = self.depth_pass
        fields = () if depth_pass is not None else inst.layout.fields   # depth only
        pos = np.array([v[0] for v in verts], dtype=np.float64)
        eye = hm.transform_points(self.modelview, pos)
        clip = hm.transform_points(self.projection, eye)
        columns, spans, per_tri = [clip], {}, {}
        at = 4
        for f in fields:
            if f.name in PER_TRIANGLE:
                with np.errstate(all="ignore"):
                    eye3 = eye[:, :3] / eye[:, 3:4]
                uv = np.array([v[3][:2] for v in verts])
                per_tri[f.name] = self._triangle_field(f.name, eye3, uv, tris)
                continue
            vals = self._vertex_field(inst, f.name, verts, eye).reshape(len(verts), -1)
            columns.append(vals)
            spans[f.name] = (at, at + vals.shape[1])
            at += vals.shape[1]
        rows, out_tris, source = raster.clip_polygons(np.concatenate(columns, axis=1), tris)
        if not len(out_tris):
            return
        xw, yw, zw, inv_w = raster.window_coordinates(rows[:, :4], self.viewport)
        X, Y = raster.snap(xw)[out_tris], raster.snap(yw)[out_tris]
        area = raster.signed_area2(X, Y)
        keep = (area != 0) & np.isfinite(inv_w[out_tris]).all(axis=1) & \
            (inv_w[out_tris] > 0).all(axis=1)
        if self.enabled(GL_CULL_FACE):
            front = area > 0 if self.front_face == GL_CCW else area < 0
            if self.cull_face == GL_BACK:
                keep &= front
            elif self.cull_face == GL_FRONT:
                keep &= ~front
            elif self.cull_face == GL_FRONT_AND_BACK:
                keep &= False
        out_tris, source = out_tris[keep], source[keep]
        m = len(out_tris)
        if not m:
            return
        seq = self._seq + np.arange(m, dtype=np.int64)
        self._seq += m
        params = {}
        for f in fields:
            if f.name in per_tri:
                v = per_tri[f.name][source]
                params[f.name] = np.repeat(v[:, None, :], 3, axis=1)
            else:
                a, b = spans[f.name]
                params[f.name] = rows[:, a:b][out_tris]
        if depth_pass is not None:
            depth_pass.batches.append({"tris": raster.Triangles(X[keep], Y[keep], zw[out_tris],
                                                                inv_w[out_tris], seq)})
            return
        self.last_view = (self.projection, tuple(self.viewport))
        self.batches.append({
            "shader": sid,
            "tris": raster.Triangles(X[keep], Y[keep], zw[out_tris], inv_w[out_tris], seq),
            "node": assign_nodes(seq, self.render_nodes, self.node_seed),
            "params": params})
