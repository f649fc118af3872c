"""The window of seed Figure 4 (scenes/mandelbrot.py) and the point its zoom
sequence (reports.mandelbrot_report) closes in on.

``CENTER``: the Misiurewicz point of the Mandelbrot set near
-0.10109636384562 + 0.95628651080914i (the critical orbit lands on a
repelling fixed point after three steps: z_3 = -z_4, z_5 = z_4), a point of
the set's boundary with no interior near it, rounded to a multiple of 2^-29 --
exact in fixed<32,29>; binary32 cannot hold it (its ulp there is 2^-27 and
2^-24).  ``WIDTH`` and ``ITERATIONS``: the picture's window and loop count,
a depth where binary32 has visibly run out of bits and fixed<32,29> has not.
"""
CENTER = (-54275697 / 2 ** 29, 513402411 / 2 ** 29)
WIDTH = 1e-6
ITERATIONS = 128
