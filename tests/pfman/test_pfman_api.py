"""The public API and the checked AST the back end consumes: exact diagnostic
rendering, types / uniformity / spans on every expression node."""
import pfman
from pfman import ast
from pfman.types import FixedFormat


def test_exact_caret_rendering():
    result = pfman.check_source("surface r()\n{\n    Ci = undefined_name + 1;\n}\n", "shader.pf")
    assert not result.ok
    assert result.render() == ("shader.pf:3:10: error: undefined name 'undefined_name'\n"
                               "    Ci = undefined_name + 1;\n"
                               "         ^")


def test_caret_with_tabs_and_note():
    text = "surface r()\n{\n\tuniform float u = 0;\n\tif (s > 0)\n\t\tu = 1;\n\tCi = u;\n}\n"
    result = pfman.check_source(text, "tabs.pf")
    rendered = result.render()
    assert rendered.startswith("tabs.pf:5:3: error: cannot assign to uniform variable 'u' under varying "
                               "control flow\n\t\tu = 1;\n\t\t^\n"
                               "tabs.pf:4:6: note: this 'if' condition is varying\n\tif (s > 0)\n\t    ^\n")


def test_many_errors_reported_in_one_compile():
    text = "surface m()\n{\n" + "".join(f"    Ci = missing{i};\n" for i in range(12)) + "}\n"
    result = pfman.check_source(text, "many.pf")
    assert [d.line for d in result.errors] == list(range(3, 15))


def test_error_limit_keeps_hostile_input_fast():
    text = "surface m() {" + "Ci = nope;" * 5000 + "}"
    result = pfman.check_source(text, "limit.pf")
    assert 0 < len(result.errors) <= 100


def walk_exprs(node):
    stack = [node]
    while stack:
        current = stack.pop()
        if isinstance(current, ast.Expr):
            yield current
        if isinstance(current, ast.Node):
            for value in vars(current).values():
                if isinstance(value, ast.Node):
                    stack.append(value)
                elif isinstance(value, list):
                    stack.extend(v for v in value if isinstance(v, ast.Node))


def test_every_expression_is_annotated_in_the_corpus():
    from pathlib import Path
    for path in sorted((Path(pfman.__file__).parent / "corpus").glob("*.pf")):
        result = pfman.check_source(path.read_text(), path.name)
        for expr in walk_exprs(result.program):
            assert expr.type is not None, (path.name, expr.span.describe())
            assert expr.uniform in (True, False), (path.name, expr.span.describe())
            assert expr.span.source is result.source
            if expr.uniform is False:
                assert expr.varying_origin, (path.name, expr.span.describe())


def test_types_and_uniformity_on_nodes():
    result = pfman.check_source("""surface t(uniform float k = 2; uniform fixed<8,4> f = 1)
    {
        float a = k * 2;
        float b = a + s;
        Ci = color(a, b, f * f);
    }""", "t.pf")
    assert result.ok, result.render()
    shader = result.program.shaders[0]
    decl_a, decl_b = shader.body.statements[0].declarators[0], shader.body.statements[1].declarators[0]
    assert decl_a.symbol.uniform and decl_a.init.uniform          # inferred uniform
    assert not decl_b.symbol.uniform and not decl_b.init.uniform  # inferred varying
    assert decl_b.init.varying_origin[0].message.startswith("'s' is varying")
    ctor = shader.body.statements[2].value
    assert str(ctor.type) == "float[3]" and ctor.type.friendly() == "color"
    product = ctor.args[2]
    assert product.type.base == FixedFormat(16, 8, True) and product.uniform


def test_fixed_types_are_fixedfloat_formats_and_wide_intermediates_are_widths():
    """One format class: the checker's fixed types are the formats the PE computes
    with.  A bottom-up width may exceed 64 bits (a FixedInfo, not a format) while
    what is stored fits: 2*zr*zi of two fixed<32,29> is 65 bits, stored in 61."""
    import fixedfloat
    assert FixedFormat is fixedfloat.FixedFormat
    result = pfman.check_source("""surface m(fixed<32,29> zr = 1; fixed<32,29> zi = 1)
    {
        fixed<32,29> w = 2 * zr * zi;
        Ci = w;
    }""", "m.pf")
    assert result.ok, result.render()
    product = result.program.shaders[0].body.statements[0].declarators[0].init
    assert (product.fixed_bottom_up.size, product.fixed_bottom_up.exp) == (65, 58)
    assert product.fixed_final == fixedfloat.FixedFormat(61, 58)
    assert isinstance(product.type.base, fixedfloat.FixedFormat)


def test_attributes_flow_through_expressions():
    result = pfman.check_source("""surface a()
    {
        vector d = P - E;
        point q = P + d * 2;
        Ci = color(d . d, q[0], 0);
    }""", "a.pf")
    assert result.ok, result.render()
    body = result.program.shaders[0].body.statements
    assert body[0].declarators[0].init.type.attribute == "transform_as_vector"
    assert body[1].declarators[0].init.type.attribute == "transform_as_point"


def test_never_raises_on_garbage():
    for text in ["", "\x00\xff", "surface", "surface x(", "}}}}", "light l() { illuminate(", "\"",
                 "surface s() { fixed<", "surface s() { Ci = ((((", "extern float f(float"]:
        result = pfman.check_source(text, "g.pf")
        result.render()
