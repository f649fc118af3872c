"""Regenerating one function reproduces its committed entries byte for byte.
(The full-file check is `python -m fitting --check`, a few minutes.)"""
from fitting.__main__ import main


def test_regenerate_ln_identical():
    assert main(["--check", "--only", "ln", "--quiet", "--processes", "1"]) == 0
