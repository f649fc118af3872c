"""reports package: the paper's tables beside ours (``python -m reports``).

``REPORTS``: report name -> module under ``reports`` with ``report() -> dict``
and ``markdown(dict) -> str`` (and optionally ``write(out_dir, dict)`` for
images), in the order ``python -m reports all`` runs them: ``pictures``
renders the frames ``table1`` and ``mandelbrot`` take their numbers from, and
``index`` (the HTML page of them all) comes last.
"""

REPORTS = {
    "table2": "table2",
    "table3": "table3",
    "precision": "precision",
    "pictures": "pictures",
    "table1": "table1",
    "table4": "table4",
    "mandelbrot": "mandelbrot_report",
    "noise": "noise_image",
    "index": "index",
}
