"""Format names of the campaigns: parse, print, clear errors."""
import pytest

from fixedfloat import BFLOAT16, FLOAT16, FLOAT32, FLOAT64, FixedFormat, FloatFormat
from fixedfloat.verify.formats import format_name, parse_format, parse_formats


@pytest.mark.parametrize("name,fmt", [
    ("binary16", FLOAT16), ("bfloat16", BFLOAT16), ("binary32", FLOAT32), ("binary64", FLOAT64),
    ("float<4,3>", FloatFormat(4, 3)), ("float< 6 , 17 >", FloatFormat(6, 17)),
    ("fixed<16,8>", FixedFormat(16, 8)), ("ufixed<8,0>", FixedFormat(8, 0, signed=False)),
    ("fixed<5,-2>", FixedFormat(5, -2)), ("ufixed<4,7>", FixedFormat(4, 7, signed=False)),
])
def test_names_parse_to_formats(name, fmt):
    assert parse_format(name) == fmt
    assert parse_format(format_name(fmt)) == fmt


def test_canonical_names():
    assert format_name(FloatFormat(5, 10)) == "binary16"
    assert format_name(FloatFormat(8, 7)) == "bfloat16"
    assert format_name(FloatFormat(4, 3)) == "float<4,3>"
    assert format_name(FixedFormat(8, 0, signed=False)) == "ufixed<8,0>"
    assert format_name(FixedFormat(12, -3)) == "fixed<12,-3>"


def test_comma_separated_lists_keep_the_commas_inside_brackets():
    assert parse_formats("float<4,3>, binary16,ufixed<8,2>") == [
        FloatFormat(4, 3), FLOAT16, FixedFormat(8, 2, signed=False)]


@pytest.mark.parametrize("bad,match", [
    ("binary8", "unknown format name 'binary8'; expected binary16"),
    ("float<4>", "unknown format name"), ("float<4,3", "unknown format name"),
    ("fixed<a,3>", "unknown format name"), ("", "unknown format name"),
    ("float<12,3>", "format 'float<12,3>': FloatFormat exp_bits=12 outside"),
    ("float<4,0>", "man_bits=0 outside"),
    ("fixed<0,3>", "format 'fixed<0,3>': fixed size 0 out of range"),
    ("ufixed<65,0>", "fixed size 65 out of range"),
])
def test_bad_names_say_what_is_wrong(bad, match):
    with pytest.raises(ValueError, match=match.replace("<", ".").replace(">", ".").replace("(", ".")):
        parse_format(bad)


def test_a_kind_refuses_the_other_family_of_formats():
    from fixedfloat.verify import normalize
    with pytest.raises(ValueError, match="fixed point .use the 'fixed' kind"):
        normalize({"kind": "ops", "formats": ["fixed<8,4>"]})
    with pytest.raises(ValueError, match="floating point .use the 'ops' kind"):
        normalize({"kind": "fixed", "formats": ["binary16"]})
    with pytest.raises(ValueError, match="at most 16 bits; binary32 has 32"):
        normalize({"kind": "ops", "formats": ["binary32"], "exhaustive": True})
    with pytest.raises(ValueError, match="unknown op 'fma'"):
        normalize({"kind": "ops", "ops": "add,fma"})
    with pytest.raises(ValueError, match="unknown campaign kind 'float'"):
        normalize({"kind": "float"})
