"""The pfman type model.

Contract: a `Type` is immutable and hashable.  It has

* `base`: a `Scalar` -- FLOAT, STRING, VOID, BOOL (result of comparisons and
  logical operators; not a declarable type) or a `FixedFormat`
  fixed<size,exp> (signed or unsigned; exp = number of fractional bits, may
  be negative or larger than size; value = integer * 2**-exp).  The format
  class is fixedfloat's, the one the PE computes with (1 to 64 bits);
  `min_value`, `max_value` and `in_range` give its range as exact Fractions.
  The bottom-up width of an intermediate result may need more than 64 bits:
  pfman.widths keeps that as a `FixedInfo`, not as a format;
* `shape`: () for a scalar, (n,) for an array, (m, n) for an array of colors etc.;
* `attribute`: None or one of TRANSFORM_ATTRIBUTES (how the value transforms
  between coordinate spaces, seed section 3.1);
* `unit`: the `unit` attribute (vector of length one, e.g. normalize's result).

Uniform/varying is *not* part of `Type`: every checked expression carries a
separate `uniform` flag (see checker.py), because the same type is used for both.

RenderMan's color/point/vector/normal are 3-element float arrays with the
attribute: color = float[3] (no attribute), point = transform_as_point float[3],
vector = transform_as_vector float[3], normal = transform_as_normal float[3].
A matrix is 16 floats, row by row (RenderMan's row-vector convention: a point
p transforms as p * M), with the attribute ``matrix``: arithmetic with a
scalar is componentwise, ``*`` and ``/`` between two matrices are the matrix
product and the product with the inverse.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from fractions import Fraction

from fixedfloat.fixed_format import FixedFormat

TRANSFORM_ATTRIBUTES = ("transform_as_point", "transform_as_vector",
                        "transform_as_normal", "transform_as_texture")
MATRIX_ATTRIBUTE = "matrix"      # a 4x4 matrix (not a transformation attribute one can write)


@dataclass(frozen=True)
class NamedScalar:
    name: str

    def __str__(self) -> str:
        return self.name


FLOAT = NamedScalar("float")
STRING = NamedScalar("string")
VOID = NamedScalar("void")
BOOL = NamedScalar("bool")


def min_value(fmt: FixedFormat) -> Fraction:
    """The smallest value of ``fmt``, exactly."""
    return Fraction(fmt.min_raw) / Fraction(2) ** fmt.exp


def max_value(fmt: FixedFormat) -> Fraction:
    """The largest value of ``fmt``, exactly."""
    return Fraction(fmt.max_raw) / Fraction(2) ** fmt.exp


def in_range(fmt: FixedFormat, value: Fraction) -> bool:
    """True if ``value`` lies within [min_value, max_value] of ``fmt`` (maybe rounded)."""
    return min_value(fmt) <= value <= max_value(fmt)


Scalar = NamedScalar | FixedFormat


@dataclass(frozen=True)
class Type:
    base: Scalar
    shape: tuple[int, ...] = ()
    attribute: str | None = None
    unit: bool = False
    # The RenderMan spelling the user wrote (color/point/vector/normal), for
    # messages only: it takes no part in equality.
    spelled: str | None = field(default=None, compare=False, hash=False)

    # --- classification -------------------------------------------------
    @property
    def is_array(self) -> bool:
        return bool(self.shape)

    @property
    def is_fixed(self) -> bool:
        return isinstance(self.base, FixedFormat)

    @property
    def is_float(self) -> bool:
        return self.base == FLOAT

    @property
    def is_numeric(self) -> bool:
        return self.is_fixed or self.is_float

    @property
    def is_string(self) -> bool:
        return self.base == STRING and not self.shape

    @property
    def is_void(self) -> bool:
        return self.base == VOID

    @property
    def is_bool(self) -> bool:
        return self.base == BOOL

    @property
    def is_triple(self) -> bool:
        """A 3-element numeric array: what color/point/vector/normal are."""
        return self.is_numeric and self.shape == (3,)

    def element(self) -> "Type":
        """The type of `x[i]` for an array `x`."""
        inner = self.shape[1:]
        return Type(self.base, inner, self.attribute if inner else None, False)

    def with_base(self, base: Scalar) -> "Type":
        return replace(self, base=base)

    def scalar(self) -> "Type":
        return Type(self.base)

    def __str__(self) -> str:
        words = []
        if self.attribute:
            words.append(self.attribute)
        if self.unit:
            words.append("unit")
        words.append(str(self.base))
        text = " ".join(words)
        for n in self.shape:
            text += f"[{n}]"
        return text

    @property
    def is_matrix(self) -> bool:
        return self.attribute == MATRIX_ATTRIBUTE and self.shape == (16,)

    def friendly(self) -> str:
        """The RenderMan name (`color`, `point`, `normal`, `matrix`...) when the
        type is one, else the pfman spelling: messages use the user's names."""
        if self.is_matrix:
            return "matrix"
        if self.shape == (3,) and self.base == FLOAT:
            if self.spelled:
                return self.spelled
            if self.attribute in RENDERMAN_NAMES:
                return RENDERMAN_NAMES[self.attribute]
        return str(self)


FLOAT_T = Type(FLOAT)
STRING_T = Type(STRING)
VOID_T = Type(VOID)
BOOL_T = Type(BOOL)
COLOR_T = Type(FLOAT, (3,), spelled="color")
POINT_T = Type(FLOAT, (3,), "transform_as_point", spelled="point")
VECTOR_T = Type(FLOAT, (3,), "transform_as_vector", spelled="vector")
NORMAL_T = Type(FLOAT, (3,), "transform_as_normal", spelled="normal")

MATRIX_T = Type(FLOAT, (16,), MATRIX_ATTRIBUTE, spelled="matrix")

RENDERMAN_TYPES = {"color": COLOR_T, "point": POINT_T, "vector": VECTOR_T, "normal": NORMAL_T,
                   "matrix": MATRIX_T}
#: The RenderMan type name of a float[3] with each transformation attribute.
RENDERMAN_NAMES = {"transform_as_point": "point", "transform_as_vector": "vector",
                   "transform_as_normal": "normal"}


def format_number(value: Fraction) -> str:
    """An exact, short spelling of a Fraction: integer, exact decimal, or p/q."""
    if value.denominator == 1:
        return str(value.numerator)
    as_float = float(value)
    if Fraction(as_float) == value:
        return repr(as_float)
    return f"{value.numerator}/{value.denominator}"
