"""Scene files for ``pfman render`` (Python programs using sim.gl) and what they share.

The scene files (``brick_wall.py``, ``ripple_mirror.py``, ``wood_planks.py``,
``bowling_pin.py``, ``mandelbrot.py``; ``simple_brick.py``, the benchmarks'
scene) are run by path (``pfman render SCENE.py``, ``reports.pictures``); the
package holds what they import: ``scenes.setup`` (the view, the light set,
texture upload, a quad), ``scenes.images`` (the procedural images they load
into texture memory), ``scenes.lathe`` (the bowling pin's surface of
revolution) and ``scenes.figure4`` (the Mandelbrot window).
"""
