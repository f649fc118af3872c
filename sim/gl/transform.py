"""The matrix calls of the API: glMatrixMode, glLoadIdentity, glPushMatrix, ...

Each matrix call multiplies the current matrix on the right, as OpenGL does
(``M = M @ T``); the matrices are binary64 (``sim.gl.hostmath``): the
products are explicit sums and the trigonometry of glRotatef,
gluPerspective and gluLookAt is an exact rational series, so the bits are the
same on every CPU.  Stack depths: 32 modelview, 2 projection and 2 texture
entries (OpenGL's minimums); overflow and underflow raise ``GLError``.
Matrix calls between glBegin and glEnd raise (GL_INVALID_OPERATION).
"""
from __future__ import annotations

import math

from . import hostmath as hm
from .constants import GL_MODELVIEW, GL_PROJECTION, GL_TEXTURE
from .errors import GLError

STACK_DEPTH = {GL_MODELVIEW: 32, GL_PROJECTION: 2, GL_TEXTURE: 2}
_MODE_NAMES = {GL_MODELVIEW: "GL_MODELVIEW", GL_PROJECTION: "GL_PROJECTION",
               GL_TEXTURE: "GL_TEXTURE"}


def _floats(call: str, name: str, values, n: int) -> list:
    try:
        out = [float(v) for v in values]
    except (TypeError, ValueError):
        raise GLError(call, name, f"expects {n} numbers, got {values!r}") from None
    if len(out) != n or not all(math.isfinite(v) for v in out):
        raise GLError(call, name, f"expects {n} finite numbers, got {values!r}")
    return out


class TransformState:
    """Mixin: the three matrix stacks (see module doc)."""

    def _init_transform(self) -> None:
        self.matrix_mode = GL_MODELVIEW
        self.stacks = {m: [hm.IDENTITY] for m in STACK_DEPTH}

    # -- helpers ------------------------------------------------------
    def _outside_begin(self, call: str) -> None:
        if self._begin is not None:
            raise GLError(call, None, "is not allowed between glBegin and glEnd")

    def matrix(self, mode: int) -> tuple:
        return self.stacks[mode][-1]

    @property
    def modelview(self) -> tuple:
        return self.stacks[GL_MODELVIEW][-1]

    @property
    def projection(self) -> tuple:
        return self.stacks[GL_PROJECTION][-1]

    @property
    def texture_matrix(self) -> tuple:
        return self.stacks[GL_TEXTURE][-1]

    def _apply(self, call: str, m: tuple) -> None:
        self._outside_begin(call)
        stack = self.stacks[self.matrix_mode]
        stack[-1] = hm.mat_mul(stack[-1], m)

    # -- the calls ----------------------------------------------------
    def glMatrixMode(self, mode: int) -> None:
        """Select the stack the matrix calls act on."""
        self._outside_begin("glMatrixMode")
        if mode not in STACK_DEPTH:
            raise GLError("glMatrixMode", mode, "expected GL_MODELVIEW, GL_PROJECTION or "
                          "GL_TEXTURE")
        self.matrix_mode = mode

    def glLoadIdentity(self) -> None:
        self._outside_begin("glLoadIdentity")
        self.stacks[self.matrix_mode][-1] = hm.IDENTITY

    def glLoadMatrixf(self, m) -> None:
        """Replace the current matrix (16 values, column-major like OpenGL)."""
        self._outside_begin("glLoadMatrixf")
        self.stacks[self.matrix_mode][-1] = hm.from_column_major(_floats("glLoadMatrixf", "m",
                                                                         m, 16))

    def glMultMatrixf(self, m) -> None:
        """Multiply by a 16-value column-major matrix."""
        self._apply("glMultMatrixf", hm.from_column_major(_floats("glMultMatrixf", "m", m, 16)))

    def glPushMatrix(self) -> None:
        self._outside_begin("glPushMatrix")
        stack = self.stacks[self.matrix_mode]
        if len(stack) >= STACK_DEPTH[self.matrix_mode]:
            raise GLError("glPushMatrix", None, f"{_MODE_NAMES[self.matrix_mode]} stack "
                          f"overflow (depth {STACK_DEPTH[self.matrix_mode]})")
        stack.append(stack[-1])

    def glPopMatrix(self) -> None:
        self._outside_begin("glPopMatrix")
        stack = self.stacks[self.matrix_mode]
        if len(stack) == 1:
            raise GLError("glPopMatrix", None,
                          f"{_MODE_NAMES[self.matrix_mode]} stack underflow")
        stack.pop()

    def glTranslatef(self, x, y, z) -> None:
        x, y, z = _floats("glTranslatef", "x, y, z", (x, y, z), 3)
        self._apply("glTranslatef", (1.0, 0.0, 0.0, x, 0.0, 1.0, 0.0, y,
                                     0.0, 0.0, 1.0, z, 0.0, 0.0, 0.0, 1.0))

    def glScalef(self, x, y, z) -> None:
        x, y, z = _floats("glScalef", "x, y, z", (x, y, z), 3)
        self._apply("glScalef", (x, 0.0, 0.0, 0.0, 0.0, y, 0.0, 0.0,
                                 0.0, 0.0, z, 0.0, 0.0, 0.0, 0.0, 1.0))

    def glRotatef(self, angle, x, y, z) -> None:
        """Rotate by ``angle`` degrees about the axis (x, y, z) (normalised)."""
        angle, x, y, z = _floats("glRotatef", "angle, x, y, z", (angle, x, y, z), 4)
        n = hm.sqrt(x * x + y * y + z * z)
        if n == 0:
            raise GLError("glRotatef", (x, y, z), "is not an axis (zero length)")
        x, y, z = x / n, y / n, z / n
        s, c = hm.sin_cos_degrees(angle)
        t = 1.0 - c
        self._apply("glRotatef", (
            x * x * t + c, x * y * t - z * s, x * z * t + y * s, 0.0,
            y * x * t + z * s, y * y * t + c, y * z * t - x * s, 0.0,
            x * z * t - y * s, y * z * t + x * s, z * z * t + c, 0.0,
            0.0, 0.0, 0.0, 1.0))

    def glFrustum(self, left, right, bottom, top, near, far) -> None:
        l, r, b, t, n, f = _floats("glFrustum", "left, right, bottom, top, near, far",
                                   (left, right, bottom, top, near, far), 6)
        if n <= 0 or f <= 0 or l == r or b == t or n == f:
            raise GLError("glFrustum", (l, r, b, t, n, f),
                          "needs near > 0, far > 0, left != right, bottom != top, near != far")
        self._apply("glFrustum", (
            2 * n / (r - l), 0.0, (r + l) / (r - l), 0.0,
            0.0, 2 * n / (t - b), (t + b) / (t - b), 0.0,
            0.0, 0.0, -(f + n) / (f - n), -2 * f * n / (f - n),
            0.0, 0.0, -1.0, 0.0))

    def glOrtho(self, left, right, bottom, top, near, far) -> None:
        l, r, b, t, n, f = _floats("glOrtho", "left, right, bottom, top, near, far",
                                   (left, right, bottom, top, near, far), 6)
        if l == r or b == t or n == f:
            raise GLError("glOrtho", (l, r, b, t, n, f),
                          "needs left != right, bottom != top, near != far")
        self._apply("glOrtho", (
            2 / (r - l), 0.0, 0.0, -(r + l) / (r - l),
            0.0, 2 / (t - b), 0.0, -(t + b) / (t - b),
            0.0, 0.0, -2 / (f - n), -(f + n) / (f - n),
            0.0, 0.0, 0.0, 1.0))

    def gluPerspective(self, fovy, aspect, near, far) -> None:
        """GLU's perspective: ``fovy`` degrees, f = cot(fovy / 2) (exact series)."""
        fovy, aspect, n, f = _floats("gluPerspective", "fovy, aspect, near, far",
                                     (fovy, aspect, near, far), 4)
        if not 0 < fovy < 180 or aspect == 0 or n <= 0 or f <= 0 or n == f:
            raise GLError("gluPerspective", (fovy, aspect, n, f),
                          "needs 0 < fovy < 180, aspect != 0, near > 0, far > 0, near != far")
        c = hm.cot_degrees(fovy / 2)
        self._apply("gluPerspective", (
            c / aspect, 0.0, 0.0, 0.0,
            0.0, c, 0.0, 0.0,
            0.0, 0.0, (f + n) / (n - f), 2 * f * n / (n - f),
            0.0, 0.0, -1.0, 0.0))

    def gluLookAt(self, eyex, eyey, eyez, centerx, centery, centerz, upx, upy, upz) -> None:
        e = _floats("gluLookAt", "eye", (eyex, eyey, eyez), 3)
        c = _floats("gluLookAt", "center", (centerx, centery, centerz), 3)
        u = _floats("gluLookAt", "up", (upx, upy, upz), 3)
        fwd = [c[i] - e[i] for i in range(3)]

        def norm(v):
            n = hm.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
            return None if n == 0 else [x / n for x in v]

        def cross(a, b):
            return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0]]

        f = norm(fwd)
        s = norm(cross(f, u)) if f is not None else None
        if f is None or s is None:
            raise GLError("gluLookAt", (e, c, u), "needs eye != center and up not parallel "
                          "to the view direction")
        up = cross(s, f)
        self._apply("gluLookAt", (
            s[0], s[1], s[2], 0.0, up[0], up[1], up[2], 0.0,
            -f[0], -f[1], -f[2], 0.0, 0.0, 0.0, 0.0, 1.0))
        self._apply("gluLookAt", (1.0, 0.0, 0.0, -e[0], 0.0, 1.0, 0.0, -e[1],
                                  0.0, 0.0, 1.0, -e[2], 0.0, 0.0, 0.0, 1.0))

    glTranslated = glTranslatef
    glScaled = glScalef
    glRotated = glRotatef
    glMultMatrixd = glMultMatrixf
    glLoadMatrixd = glLoadMatrixf
