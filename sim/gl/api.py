"""The module-level OpenGL functions: each acts on the current context.

Every ``gl*`` / ``glu*`` method of ``sim.gl.Context`` has a function of the
same name, arguments and docstring here (PyOpenGL's names, so OpenGL code
ports with ``from sim.gl import *``); it calls the method of
``sim.gl.context.current()``.
"""
from __future__ import annotations

import functools

from .context import Context, current


def _forward(name: str):
    method = getattr(Context, name)

    @functools.wraps(method)
    def call(*args, **kwargs):
        return getattr(current(), name)(*args, **kwargs)
    return call


NAMES = sorted(n for n in dir(Context)
               if (n.startswith("gl") and n[2:3].isupper()) or (n.startswith("glu") and n[3:4].isupper()))
for _name in NAMES:
    globals()[_name] = _forward(_name)

__all__ = list(NAMES)
