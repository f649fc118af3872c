"""Campaign specs the runner's tests share."""

#: float<4,3>, every pair, every rounding mode: the fast engine against the microcode (bits
#: and cycles; the quickest all-pairs campaign, ~1-2 s in one process)
ALL_PAIRS = {"kind": "ops", "formats": ["float<4,3>"], "exhaustive": True, "modes": "all",
             "against": "microcode", "chunk_size": 8192}
