"""Verification campaigns that scale out: ``python -m fixedfloat.verify`` and this API.

Kinds: ``ops`` (IEEE + - * / sqrt: engine against an independent reference or against the
other engine), ``fixed`` (Fixed ops and casts against the Fraction reference), ``math``
(mathlib functions over every binary32 of a domain against the float64 references of
``fixedfloat.reference.libm``).  A campaign is a
JSON-able spec (``campaign.py``); ``run`` cuts it into deterministic chunks
(``chunking.py``), runs them in this process, on local processes or on dask.distributed
(``backends.py``), checkpoints each result (``checkpoint.py``) and merges them in chunk order
into a document whose schema ``report.py`` writes down.  The README's "Verification
campaigns" section shows the command line and a dask cluster on several machines.
"""
from .campaign import KINDS, fingerprint, normalize
from .formats import format_name, parse_format, parse_formats
from .run import ChunkFailed, Result, run, write

__all__ = ["KINDS", "fingerprint", "normalize", "format_name", "parse_format", "parse_formats",
           "ChunkFailed", "Result", "run", "write"]
