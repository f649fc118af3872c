"""Fixed-point width inference (seed 6.3.2), checked against values computed
here independently: exact integer ranges enumerated or bounded in the test,
and brute-force wrap-around evaluation for the trimming rule."""
import itertools
from fractions import Fraction

import pfman
from pfman import ast


def bits_for_signed_range(lo, hi):
    """Smallest n with -2**(n-1) <= lo and hi <= 2**(n-1)-1 (independent of pfman)."""
    n = 1
    while not (-(2 ** (n - 1)) <= lo and hi <= 2 ** (n - 1) - 1):
        n += 1
    return n


def checked(source):
    result = pfman.check_source(source, "widths.pf")
    assert result.ok, result.render()
    return result.program


def fixed_exprs(program):
    """Every fixed-point expression node, by source text."""
    found = {}
    stack = list(program.items)
    while stack:
        node = stack.pop()
        if isinstance(node, ast.Expr) and node.fixed_final is not None:
            found.setdefault(" ".join(node.span.text.split()), node)
        if isinstance(node, ast.Node):
            for value in vars(node).values():
                if isinstance(value, ast.Node):
                    stack.append(value)
                elif isinstance(value, list):
                    stack.extend(v for v in value if isinstance(v, ast.Node))
    return found


def test_fourteen_bit_add_gives_fifteen_bits():
    program = checked("""surface w(uniform fixed<14,0> a = 1, b = 2) {
        fixed<16,0> c = a + b;  Ci = c; }""")
    node = fixed_exprs(program)["a + b"]
    lo, hi = -(2 ** 13) * 2, (2 ** 13 - 1) * 2
    assert (node.fixed_bottom_up.size, node.fixed_bottom_up.exp) == (bits_for_signed_range(lo, hi), 0) == (15, 0)
    assert node.fixed_final.size == 15     # a 16-bit destination needs no trimming


def test_product_size_and_exponent_are_sums():
    program = checked("""surface w(uniform fixed<12,4> a = 1; uniform fixed<10,6> b = 0.5) {
        fixed<40,20> c = a * b;  Ci = c; }""")
    node = fixed_exprs(program)["a * b"]
    corners = [x * y for x in (-(2 ** 11), 2 ** 11 - 1) for y in (-(2 ** 9), 2 ** 9 - 1)]
    assert node.fixed_bottom_up.exp == 4 + 6
    assert node.fixed_bottom_up.size == bits_for_signed_range(min(corners), max(corners)) == 12 + 10


def test_negation_grows_one_bit():
    program = checked("""surface w(uniform fixed<8,3> a = 1) { fixed<16,3> c = -a; Ci = c; }""")
    node = fixed_exprs(program)["-a"]
    assert node.fixed_bottom_up.size == bits_for_signed_range(-127, 128) == 9
    assert node.fixed_bottom_up.exp == 3


def test_unsigned_and_ranges_are_tracked_through_sums():
    program = checked("""surface w(uniform unsigned fixed<8,0> a = 1, b = 2, c = 3) {
        fixed<16,0> d = a + b + c; Ci = d; }""")
    exprs = fixed_exprs(program)
    assert exprs["a + b"].fixed_bottom_up.size == (255 * 2).bit_length() == 9
    assert exprs["a + b + c"].fixed_bottom_up.size == (255 * 3).bit_length() == 10
    assert not exprs["a + b + c"].fixed_bottom_up.signed


def test_literals_get_smallest_exact_format():
    program = checked("""surface w(uniform fixed<8,0> a = 1; uniform fixed<8,4> b = 1) {
        fixed<16,4> c = a + 5 + b * 0.75 - 3; Ci = c; }""")
    exprs = fixed_exprs(program)
    five, three_quarters = exprs["5"].fixed_bottom_up, exprs["0.75"].fixed_bottom_up
    assert (five.size, five.exp, five.signed) == (3, 0, False)          # 101
    assert (three_quarters.size, three_quarters.exp) == (2, 2)          # 0.11
    assert exprs["b * 0.75"].fixed_bottom_up.exp == 6


def test_float_mixed_with_fixed_is_float():
    program = checked("""surface w(uniform fixed<8,0> a = 1) { float c = a * s; Ci = c; }""")
    assert "a * s" not in fixed_exprs(program)


def test_trimming_to_the_destination():
    program = checked("""surface w(uniform fixed<14,0> a = 1, b = 2) {
        fixed<8,0> c = a + b;  fixed<8,0> d = a * b - a; Ci = c + d; }""")
    exprs = fixed_exprs(program)
    assert exprs["a + b"].fixed_bottom_up.size == 15
    assert exprs["a + b"].fixed_final.size == 8
    assert exprs["a * b - a"].fixed_final.size == 8
    assert exprs["a * b"].fixed_bottom_up.size == 28 and exprs["a * b"].fixed_final.size == 8
    # even a variable read needs only the low 8 bits under this limit
    assert exprs["a"].fixed_bottom_up.size == 14 and exprs["a"].fixed_final.size == 8


def test_trimming_never_applies_below_a_division():
    program = checked("""surface w(uniform fixed<14,0> a = 1, b = 2) {
        fixed<8,0> c = (a + b) / b; Ci = c; }""")
    exprs = fixed_exprs(program)
    assert exprs["a + b"].fixed_final.size == 15      # the divide consumes all of it


def _wrap(value, size, signed):
    value %= 2 ** size
    if signed and value >= 2 ** (size - 1):
        value -= 2 ** size
    return value


def test_trimming_preserves_stored_value_exhaustively():
    """For small formats, evaluating with the trimmed intermediate sizes (wrapping
    each intermediate to its final size) stores the same value as exact arithmetic."""
    program = checked("""surface w(uniform fixed<5,1> a = 1; uniform fixed<4,2> b = 1; uniform fixed<6,0> c = 1) {
        fixed<4,1> d = a * b + c - a; Ci = d; }""")
    exprs = fixed_exprs(program)
    product, sum_, whole = exprs["a * b"], exprs["a * b + c"], exprs["a * b + c - a"]
    assert whole.fixed_final.size < whole.fixed_bottom_up.size   # something was trimmed

    def as_int(value, fmt):      # integer at the format's exponent
        scaled = value * 2 ** fmt.exp
        assert scaled.denominator == 1
        return int(scaled)

    def trimmed(value, node):
        fmt = node.fixed_final
        return Fraction(_wrap(as_int(value, fmt), fmt.size, fmt.signed), 2 ** fmt.exp)

    def store(value):            # into fixed<4,1>: truncate then wrap
        scaled = value * 2
        floor = scaled.numerator // scaled.denominator
        return _wrap(floor, 4, True)

    for ai, bi, ci in itertools.product(range(-16, 16), range(-8, 8), range(-32, 32)):
        a, b, c = Fraction(ai, 2), Fraction(bi, 4), Fraction(ci)
        exact = a * b + c - a
        p = trimmed(a * b, product)
        s = trimmed(p + c, sum_)
        w = trimmed(s - a, whole)
        assert store(w) == store(exact), (a, b, c)


def test_dump_widths_lists_expressions_with_spans():
    from pfman.widths import dump_widths
    program = checked("""surface w(uniform fixed<14,0> a = 1, b = 2) {
    fixed<8,0> c = a + b; Ci = c; }""")
    text = dump_widths(program)
    assert "2:20-2:24  a + b  bottom-up fixed<15,0> [-16384, 16382]  final fixed<8,0>" in text
