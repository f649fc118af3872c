"""Scene files for ``pfman render`` (Python programs using sim.gl) and what they share.

The scene files (``brick_wall.py``, ``ripple_reflection.py``, ``wood_planks.py``,
``bowling_pin.py``, ``mandelbrot.py``) are run by path (``pfman render SCENE.py``,
``reports.pictures``); the package holds what they import: ``scenes.images``,
the procedural images they load into texture memory, and ``scenes.lathe``, the
surface of revolution of the bowling pin.
"""
