"""Flush-to-zero on top of an exact IEEE reference (``float_int`` or ``float_rational``).

Shares no code with fixedfloat.  The rule it states: a subnormal operand reads as a zero of
its sign; the exact result is rounded to the format's precision with an unbounded exponent,
and a rounded result below the smallest normal magnitude 2**emin becomes a zero of the
result's sign (overflow as without flush-to-zero).  It runs the wrapped reference in a format
with the same precision and two more exponent bits, where every such rounding happens in the
normal range (products and quotients of the narrow format's normals stay normal there), and
maps the result back.
"""
from __future__ import annotations


def _fields(bits, e, m):
    return bits >> (e + m), (bits >> m) & ((1 << e) - 1), bits & ((1 << m) - 1)


def _widen(bits, e, m):
    """Narrow encoding -> wide encoding (two more exponent bits), subnormals flushed."""
    s, ef, fr = _fields(bits, e, m)
    sign = s << (e + 2 + m)
    top, wtop = (1 << e) - 1, (1 << (e + 2)) - 1
    if ef == 0:
        return sign
    if ef == top:
        return sign | (wtop << m) | fr
    bias, wbias = (1 << (e - 1)) - 1, (1 << (e + 1)) - 1
    return sign | ((ef - bias + wbias) << m) | fr


def _narrow(bits, e, m, mode):
    """Wide result -> narrow encoding: below 2**emin -> signed zero, above the largest
    finite -> inf or the largest finite by ``mode``."""
    s, ef, fr = _fields(bits, e + 2, m)
    sign = s << (e + m)
    top, wtop = (1 << e) - 1, (1 << (e + 2)) - 1
    if ef == 0:
        return sign                              # zero (the wide result is never subnormal)
    if ef == wtop:
        return sign | (top << m) | fr
    bias, wbias = (1 << (e - 1)) - 1, (1 << (e + 1)) - 1
    ue = ef - wbias                              # unbiased exponent
    if ue < 1 - bias:
        return sign
    if ue > bias:
        to_inf = mode in ("half_even", "half_away", "half_up", "stochastic") \
            or (mode == "up" and s == 0) \
            or (mode == "down" and s == 1)
        return sign | ((top << m) if to_inf else ((top << m) - 1))
    return sign | ((ue + bias) << m) | fr


def op(reference, name, a, b, e, m, mode):
    """``reference.op(name, a, b, Fmt(e, m), mode)`` with flush-to-zero: bits or "nan"."""
    wide = reference.Fmt(e + 2, m)
    r = reference.op(name, _widen(a, e, m), None if b is None else _widen(b, e, m), wide, mode)
    return r if r == "nan" else _narrow(r, e, m, mode)
