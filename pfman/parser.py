"""Parser: tokens -> AST (recursive descent).

Contract: `parse(source, sink) -> ast.Program` never raises for any input.
Syntax errors go to the sink; the parser then resynchronises at the next
';', ',', ')' or '}' of the construct it was in -- an argument of a call
(at its ',' or ')'), a parameter of a shader or function (its ',', ';' or
')'), a statement (its ';' or the '}' of its block), else the next top-level
item -- so one mistake gives one error and a compile reports several
independent ones.  Nesting (statements + expressions) deeper than MAX_NESTING,
or expression trees deeper than MAX_NESTING, produce one diagnostic instead
of a RecursionError.

Grammar (EBNF; `{x}` = zero or more, `[x]` = optional, terminals quoted).
It accepts RenderMan style (implicit globals, ';' between parameter groups,
`color`/`point`...) and pfman style (explicit standard parameters, ',' between
parameters, fixed<size,exp>, transformation attributes before or after the
base type).

    program      = { toplevel } EOF ;
    toplevel     = shader | function | extern ;
    shader       = shaderkind IDENT "(" [ params ] ")" block ;
    shaderkind   = "surface" | "light" | "displacement" | "volume" | "imager" ;
                   (* the last three are words only here: elsewhere identifiers *)
    function     = typespec IDENT "(" [ params ] ")" block ;
    extern       = "extern" typespec IDENT "(" [ params ] ")" ";" ;
    params       = param_group { ( ";" | "," ) param_group } [ ";" ] ;
    param_group  = typespec param { "," param } ;   (* ',' + a type starts a new group *)
    param        = IDENT [ "[" [ INT ] "]" ] [ "=" expr ] ;

    typespec     = { detail | "output" | attribute } basetype { attribute } ;
    detail       = "uniform" | "varying" ;
    attribute    = "transform_as_point" | "transform_as_vector"
                 | "transform_as_normal" | "transform_as_texture" | "unit" ;
    basetype     = "float" | "string" | "void" | "color" | "point" | "vector" | "normal"
                 | "matrix" | [ "unsigned" ] "fixed" "<" INT "," [ "-" ] INT ">" ;

    block        = "{" { statement } "}" ;
    statement    = block
                 | declaration
                 | "if" "(" expr ")" statement [ "else" statement ]
                 | "while" "(" expr ")" statement
                 | "for" "(" [ simple | declaration_nosemi ] ";" [ expr ] ";" [ simple ] ")" statement
                 | "break" [ INT ] ";" | "continue" [ INT ] ";"
                 | "return" [ expr ] ";"
                 | "illuminance" "(" [ STRING "," ] expr [ "," expr "," expr ] ")" statement
                 | "illuminate" "(" expr [ "," expr "," expr ] ")" statement
                 | "solar" "(" [ expr "," expr ] ")" statement
                 | "extern" typespec IDENT { "," IDENT } ";"   (* a function's use of a global *)
                 | "gather" "(" args ")" statement [ "else" statement ]   (* refused *)
                 | simple ";"
                 | ";" ;
    declaration  = typespec declarator { "," declarator } ";" ;
    declarator   = IDENT [ "[" [ INT ] "]" ] [ "=" expr ] ;   (* a[]: sized by its initialiser *)
    simple       = expr [ assign_op expr ] ;           (* assignment is a statement *)
    assign_op    = "=" | "+=" | "-=" | "*=" | "/=" ;

    expr         = or_expr [ "?" expr ":" expr ] ;
    (* binary operators, loosest first; all left associative:
         ||      &&      == !=      < > <= >=      + -
         ^ (cross product)      * / % (% is mod)      . (dot product)
       The placement of '^' and '.' follows the RenderMan grammar;
       the rest is C. *)
    unary        = ( "-" | "+" | "!" ) unary | postfix ;
    postfix      = primary { "[" expr "]" } ;
    primary      = NUMBER | STRING
                 | IDENT [ "(" [ args ] ")" ]
                 | "(" expr ")"
                 | "(" expr "," expr { "," expr } ")"     (* untyped triple: its context's type *)
                 | "{" [ args ] "}"                       (* array literal *)
                 | basetype [ STRING ] "(" args ")"       (* constructor: color(1,0,0), point "shader" (0,0,0) *)
                 | basetype [ STRING ] unary ;            (* typecast: color noise(P) *)
    args         = expr { "," expr } ;
"""
from __future__ import annotations

import bisect

from . import ast
from .diagnostics import DiagnosticSink
from .lexer import Token
from .source import Span

MAX_NESTING = 256

TYPE_WORDS = frozenset("float fixed unsigned string void color point vector normal matrix".split())
ATTRIBUTE_WORDS = frozenset("transform_as_point transform_as_vector transform_as_normal "
                            "transform_as_texture unit".split())
DETAIL_WORDS = frozenset(("uniform", "varying"))
TYPESPEC_START = TYPE_WORDS | ATTRIBUTE_WORDS | DETAIL_WORDS | {"output"}
ASSIGN_OPS = ("=", "+=", "-=", "*=", "/=")
#: Shader kinds that are plain identifiers outside a shader definition.
CONTEXTUAL_SHADER_KINDS = ("displacement", "volume", "imager")
#: Names some shaders use for kinds RenderMan spells differently, or cannot run here.
OTHER_SHADER_KINDS = {
    "atmosphere": "write 'volume' (atmosphere, interior and exterior shaders are volume shaders)",
    "interior": "write 'volume' (atmosphere, interior and exterior shaders are volume shaders)",
    "exterior": "write 'volume' (atmosphere, interior and exterior shaders are volume shaders)",
    "transformation": "transformation shaders are not available on PixelFlow (they bend the "
                      "geometry before rendering; pfman shades after visibility)",
}

BINARY_PRECEDENCE = {
    "||": 1, "&&": 2, "==": 3, "!=": 3,
    "<": 4, ">": 4, "<=": 4, ">=": 4,
    "+": 5, "-": 5, "^": 6, "*": 7, "/": 7, "%": 7, ".": 8,
}


class ParseError(Exception):
    """A syntax error already reported; unwind to the nearest recovery point."""


class NestingTooDeep(Exception):
    """Nesting limit hit (already reported); unwind to the top level."""


class Parser:
    def __init__(self, tokens: list[Token], sink: DiagnosticSink, lexical_errors: list = ()):
        self.tokens = tokens
        self.pos = 0
        self.sink = _QuietAfterLexicalErrors(sink, sorted(lexical_errors), self)
        self.nesting = 0
        self.statement_start = (0,)   # Span.order where the innermost statement began

    # ------------------------------------------------------------------
    # token helpers
    @property
    def tok(self) -> Token:
        return self.tokens[self.pos]

    def peek(self, offset: int = 1) -> Token:
        return self.tokens[min(self.pos + offset, len(self.tokens) - 1)]

    def advance(self) -> Token:
        token = self.tokens[self.pos]
        if token.kind != "EOF":
            self.pos += 1
        return token

    def check(self, text: str) -> bool:
        return self.tok.kind in ("OP", "KEYWORD") and self.tok.text == text

    def match(self, text: str) -> Token | None:
        if self.check(text):
            return self.advance()
        return None

    def expect(self, text: str, context: str = "") -> Token:
        if self.check(text):
            return self.advance()
        found = self.describe(self.tok)
        message = f"expected '{text}'{' ' + context if context else ''}, found {found}"
        if self.tok.text == "=" and text in (")", ";", "]", ","):
            message += "; assignment is a statement in pfman, not an expression (did you mean '=='?)"
        self.sink.error(message, self.tok.span)
        raise ParseError()

    def expect_ident(self, what: str) -> Token:
        if self.tok.kind == "IDENT":
            return self.advance()
        if self.tok.kind == "KEYWORD":
            self.sink.error(f"'{self.tok.text}' is a reserved word and cannot be used as {what}", self.tok.span)
        else:
            self.sink.error(f"expected {what}, found {self.describe(self.tok)}", self.tok.span)
        raise ParseError()

    @staticmethod
    def describe(token: Token) -> str:
        if token.kind == "EOF":
            return "end of file"
        if token.kind == "STRING":
            return "a string"
        return f"'{token.text}'"

    def at_typespec_start(self) -> bool:
        return self.tok.kind == "KEYWORD" and self.tok.text in TYPESPEC_START

    def enter(self, span: Span) -> None:
        self.nesting += 1
        if self.nesting > MAX_NESTING:
            self.sink.error(f"nesting is too deep (more than {MAX_NESTING} levels of blocks, "
                            "parentheses or operators); simplify this code", span)
            raise NestingTooDeep()

    def leave(self) -> None:
        self.nesting -= 1

    def finish(self, node: ast.Expr, *children: ast.Expr | None) -> ast.Expr:
        """Record the tree depth of an expression node and bound it."""
        depth = 1 + max((getattr(c, "_depth", 1) for c in children if c is not None), default=0)
        node._depth = depth
        if depth > MAX_NESTING:
            self.sink.error(f"expression is too deeply nested (more than {MAX_NESTING} levels); "
                            "split it into several statements", node.span)
            raise NestingTooDeep()
        return node

    # ------------------------------------------------------------------
    # top level
    def parse_program(self) -> ast.Program:
        start = self.tok.span
        items: list[ast.Node] = []
        while self.tok.kind != "EOF":
            before = self.pos
            self.statement_start = self.tok.span.order
            try:
                item = self.parse_toplevel()
                if item is not None:
                    items.append(item)
            except (ParseError, NestingTooDeep):
                self.nesting = 0
                self.sync_toplevel(before)
            if self.pos == before:
                self.advance()
        return ast.Program(start.to(self.tok.span), items)

    def sync_toplevel(self, item_start: int) -> None:
        """Skip the whole top-level item that began at token index `item_start`:
        up to a ';' before any '{', or to the '}' matching its first '{'."""
        error_pos = self.pos
        self.pos = item_start
        depth = 0
        parens = 0
        while self.tok.kind != "EOF":
            token = self.advance()
            if token.kind == "OP" and token.text in ("(", ")") and depth == 0:
                parens = max(0, parens + (1 if token.text == "(" else -1))
                continue
            if token.kind != "OP":
                if depth == 0 and self.pos > error_pos and self.at_shader_start():
                    return
                if depth == 0 and self.pos > error_pos and self.tok.kind == "KEYWORD" \
                        and self.tok.text == "extern":
                    return
                continue
            if token.text == "{":
                depth += 1
            elif token.text == "}":
                depth -= 1
                if depth <= 0 and self.pos > error_pos:
                    return
            elif token.text == ";" and depth == 0 and parens == 0 and self.pos > error_pos:
                return

    def at_shader_start(self) -> bool:
        """At ``surface``/``light``, or ``displacement``/``volume``/``imager`` NAME."""
        token = self.tok
        if token.kind == "KEYWORD" and token.text in ("surface", "light"):
            return True
        return token.kind == "IDENT" and token.text in CONTEXTUAL_SHADER_KINDS \
            and self.peek().kind == "IDENT"

    def parse_toplevel(self) -> ast.Node | None:
        token = self.tok
        if self.at_shader_start():
            return self.parse_shader()
        if token.kind == "KEYWORD" and token.text == "extern":
            return self.parse_extern()
        if self.at_typespec_start():
            return self.parse_function()
        if token.kind == "IDENT" and token.text in OTHER_SHADER_KINDS and self.peek().kind == "IDENT":
            self.sink.error(f"'{token.text}' is not a pfman shader kind: "
                            f"{OTHER_SHADER_KINDS[token.text]}", token.span)
            raise ParseError()
        self.sink.error(f"expected a shader (surface, light, displacement, volume or imager), a "
                        f"function or an 'extern' declaration, found {self.describe(token)}", token.span)
        raise ParseError()

    def parse_shader(self) -> ast.ShaderDef:
        kind = self.advance()
        name = self.expect_ident("a shader name")
        params = self.parse_params()
        body = self.parse_block()
        return ast.ShaderDef(kind.span.to(body.span), kind.text, name.text, name.span, params, body)

    def parse_function(self) -> ast.FunctionDef:
        return_type = self.parse_typespec()
        name = self.expect_ident("a function name")
        params = self.parse_params()
        if self.check(";"):
            self.sink.error(f"function '{name.text}' has no body; declare external functions "
                            f"with 'extern'", self.tok.span)
            self.advance()
            return None
        body = self.parse_block()
        return ast.FunctionDef(return_type.span.to(body.span), return_type, name.text, name.span, params, body)

    def parse_extern(self) -> ast.ExternDecl:
        keyword = self.advance()
        return_type = self.parse_typespec()
        name = self.expect_ident("a function name")
        params = self.parse_params()
        end = self.expect(";", "after an extern declaration")
        return ast.ExternDecl(keyword.span.to(end.span), return_type, name.text, name.span, params)

    def parse_params(self) -> list[ast.Param]:
        self.expect("(", "to start the parameter list")
        params: list[ast.Param] = []
        typespec = None
        while not self.check(")") and self.tok.kind != "EOF":
            try:
                if self.at_typespec_start():
                    typespec = self.parse_typespec()
                elif typespec is None:
                    self.sink.error(f"expected a parameter type, found {self.describe(self.tok)}",
                                    self.tok.span)
                    raise ParseError()
                name = self.expect_ident("a parameter name")
                array_size = self.parse_array_size(allow_unsized=True)
                default = None
                if self.match("="):
                    default = self.parse_expr()
                end = default.span if default is not None else name.span
                params.append(ast.Param(name.span.to(end), typespec, name.text, name.span, array_size,
                                        default))
                if not (self.check(",") or self.check(";") or self.check(")")):
                    self.sink.error(f"expected ',', ';' or ')' after parameter '{name.text}', found "
                                    f"{self.describe(self.tok)}", self.tok.span)
                    raise ParseError()
            except ParseError:
                # recover at this parameter's ',' or ';', or the list's ')'
                stop = self.sync_to((",", ";", ")"))
                if stop is None:
                    raise
                if stop == ")":
                    break
            if self.match(","):
                continue
            if self.match(";"):
                typespec = None
                continue
            break
        self.expect(")", "to close the parameter list")
        return params

    def sync_to(self, stops: tuple) -> str | None:
        """Skip tokens, brackets balanced, up to one of ``stops`` at this
        nesting level (not consumed; returned), or None at a '{' / '}' /
        end of file that ends the construct."""
        depth = 0
        while self.tok.kind != "EOF":
            text = self.tok.text if self.tok.kind == "OP" else None
            if depth == 0 and text in stops:
                return text
            if text in ("(", "["):
                depth += 1
            elif text in (")", "]"):
                if depth == 0:
                    return None
                depth -= 1
            elif text in ("{", "}") or (text == ";" and ";" not in stops):
                return None
            self.advance()
        return None

    def parse_array_size(self, allow_unsized: bool = False) -> int | None:
        if not self.match("["):
            return None
        if allow_unsized and self.match("]"):
            return ast.UNSIZED
        token = self.tok
        if token.kind != "NUMBER" or token.value.denominator != 1 or token.value < 1:
            self.sink.error("array size must be a positive integer constant", token.span)
            raise ParseError()
        self.advance()
        if token.value > 4096:
            self.sink.error("array size is too large (at most 4096 elements)", token.span)
        self.expect("]", "after the array size")
        return min(int(token.value), 4096)

    # ------------------------------------------------------------------
    # types
    def parse_typespec(self) -> ast.TypeSpec:
        start = self.tok.span
        detail = None
        output = False
        attributes: list[str] = []
        while self.tok.kind == "KEYWORD" and self.tok.text in (DETAIL_WORDS | ATTRIBUTE_WORDS | {"output"}):
            word = self.advance()
            if word.text in DETAIL_WORDS:
                if detail is not None:
                    self.sink.error(f"'{word.text}' conflicts with earlier '{detail}'", word.span)
                detail = word.text
            elif word.text == "output":
                output = True
            else:
                attributes.append(word.text)
        spec = self.parse_basetype("a type")
        while self.tok.kind == "KEYWORD" and self.tok.text in ATTRIBUTE_WORDS:
            attributes.append(self.advance().text)
        spec.span = start.to(self.tokens[self.pos - 1].span)
        spec.detail = detail
        spec.output = output
        spec.attributes = tuple(attributes)
        return spec

    def parse_basetype(self, what: str) -> ast.TypeSpec:
        token = self.tok
        if token.kind != "KEYWORD" or token.text not in TYPE_WORDS:
            self.sink.error(f"expected {what}, found {self.describe(token)}", token.span)
            raise ParseError()
        self.advance()
        if token.text == "unsigned":
            if not self.check("fixed"):
                self.sink.error("'unsigned' must be followed by 'fixed<size,exp>'", self.tok.span)
                raise ParseError()
            spec = self.parse_fixed_args(self.advance())
            spec.signed = False
            spec.span = token.span.to(spec.span)
            return spec
        if token.text == "fixed":
            return self.parse_fixed_args(token)
        return ast.TypeSpec(token.span, token.text)

    def parse_fixed_args(self, fixed_token: Token) -> ast.TypeSpec:
        self.expect("<", "after 'fixed' (write fixed<size,exp>)")
        size = self.parse_int_constant("the fixed-point size")
        self.expect(",", "between fixed-point size and exponent")
        exp = self.parse_int_constant("the fixed-point exponent", allow_negative=True)
        close = self.expect(">", "to close fixed<size,exp>")
        span = fixed_token.span.to(close.span)
        if not 1 <= size <= 64:
            self.sink.error(f"fixed-point size must be between 1 and 64 bits, not {size}", span)
            size = max(1, min(size, 64))
        if abs(exp) > 1024:
            self.sink.error(f"fixed-point exponent {exp} is out of range (-1024..1024)", span)
            exp = 0
        return ast.TypeSpec(span, "fixed", fixed_size=size, fixed_exp=exp)

    def parse_int_constant(self, what: str, allow_negative: bool = False) -> int:
        negative = allow_negative and self.match("-") is not None
        token = self.tok
        if token.kind != "NUMBER" or token.value.denominator != 1:
            self.sink.error(f"expected an integer for {what}, found {self.describe(token)}", token.span)
            raise ParseError()
        self.advance()
        value = int(token.value)
        return -value if negative else value

    # ------------------------------------------------------------------
    # statements
    def parse_block(self) -> ast.Block:
        open_brace = self.expect("{", "to start a block")
        self.enter(open_brace.span)
        try:
            statements: list[ast.Stmt] = []
            while not self.check("}") and self.tok.kind != "EOF":
                before = self.pos
                try:
                    statements.append(self.parse_statement())
                except ParseError:
                    self.sync_statement()
                if self.pos == before and not self.check("}"):
                    self.advance()
            close = self.expect("}", "to close the block")
            return ast.Block(open_brace.span.to(close.span), statements)
        finally:
            self.leave()

    def sync_statement(self) -> None:
        """Skip past the next ';' (or stop before a '}' closing the current block)."""
        depth = 0
        while self.tok.kind != "EOF":
            if self.check("{"):
                depth += 1
            elif self.check("}"):
                if depth == 0:
                    return
                depth -= 1
                if depth == 0:
                    self.advance()
                    return
            elif self.check(";") and depth == 0:
                self.advance()
                return
            self.advance()

    def parse_statement(self) -> ast.Stmt:
        token = self.tok
        self.enter(token.span)
        outer_start, self.statement_start = self.statement_start, token.span.order
        try:
            return self._parse_statement(token)
        finally:
            self.statement_start = outer_start
            self.leave()

    def _parse_statement(self, token: Token) -> ast.Stmt:
        if token.kind == "OP" and token.text == "{":
            return self.parse_block()
        if token.kind == "OP" and token.text == ";":
            self.advance()
            return ast.Empty(token.span)
        if self.at_typespec_start():
            decl = self.parse_declaration()
            self.expect(";", "after the declaration")
            return decl
        if token.kind == "KEYWORD":
            handler = {
                "if": self.parse_if, "while": self.parse_while, "for": self.parse_for,
                "break": self.parse_break_continue, "continue": self.parse_break_continue,
                "return": self.parse_return, "illuminance": self.parse_illuminance,
                "illuminate": self.parse_illuminate, "solar": self.parse_solar,
            }.get(token.text)
            if handler is not None:
                return handler()
            if token.text == "else":
                self.sink.error("'else' without a matching 'if'", token.span)
                raise ParseError()
            if token.text == "extern":
                return self.parse_extern_variables()
        if token.kind == "IDENT" and token.text == "gather" and self.peek().text == "(":
            return self.parse_gather()
        statement = self.parse_simple()
        self.expect(";", "after the statement")
        return statement

    def parse_extern_variables(self) -> ast.ExternVar:
        keyword = self.advance()
        typespec = self.parse_typespec()
        names = [self.expect_ident("a variable name")]
        self.parse_array_size(allow_unsized=True)
        while self.match(","):
            names.append(self.expect_ident("a variable name"))
            self.parse_array_size(allow_unsized=True)
        end = self.expect(";", "after the extern declaration")
        return ast.ExternVar(keyword.span.to(end.span), typespec, [n.text for n in names],
                             [n.span for n in names])

    def parse_gather(self) -> ast.Unavailable:
        keyword = self.advance()
        self.parse_paren_args("gather")
        body = self.parse_statement()
        else_branch = self.parse_statement() if self.match("else") else None
        return ast.Unavailable(keyword.span, "gather", body, else_branch)

    def parse_declaration(self) -> ast.VarDecl:
        typespec = self.parse_typespec()
        declarators = []
        while True:
            name = self.expect_ident("a variable name")
            array_size = self.parse_array_size(allow_unsized=True)
            init = None
            if self.match("="):
                init = self.parse_expr()
            end = init.span if init is not None else self.tokens[self.pos - 1].span
            declarators.append(ast.Declarator(name.span.to(end), name.text, name.span, array_size, init))
            if not self.match(","):
                break
        return ast.VarDecl(typespec.span.to(declarators[-1].span), typespec, declarators)

    def parse_simple(self) -> ast.Stmt:
        expr = self.parse_expr()
        if self.tok.kind == "OP" and self.tok.text in ASSIGN_OPS:
            op = self.advance()
            if not isinstance(expr, (ast.Name, ast.Index)):
                self.sink.error("the left side of an assignment must be a variable or an array element",
                                expr.span)
            value = self.parse_expr()
            return ast.Assign(expr.span.to(value.span), expr, op.text, value)
        return ast.ExprStmt(expr.span, expr)

    def parse_condition(self, keyword: str) -> ast.Expr:
        self.expect("(", f"after '{keyword}'")
        condition = self.parse_expr()
        self.expect(")", f"to close the '{keyword}' condition")
        return condition

    def parse_if(self) -> ast.If:
        keyword = self.advance()
        condition = self.parse_condition("if")
        then_branch = self.parse_statement()
        else_branch = None
        if self.match("else"):
            else_branch = self.parse_statement()
        end = (else_branch or then_branch).span
        return ast.If(keyword.span.to(end), condition, then_branch, else_branch)

    def parse_while(self) -> ast.While:
        keyword = self.advance()
        condition = self.parse_condition("while")
        body = self.parse_statement()
        return ast.While(keyword.span.to(body.span), condition, body)

    def parse_for(self) -> ast.For:
        keyword = self.advance()
        self.expect("(", "after 'for'")
        init = None
        if not self.check(";"):
            init = self.parse_declaration() if self.at_typespec_start() else self.parse_simple()
        self.expect(";", "after the 'for' initialiser")
        condition = None if self.check(";") else self.parse_expr()
        self.expect(";", "after the 'for' condition")
        step = None if self.check(")") else self.parse_simple()
        self.expect(")", "to close the 'for' header")
        body = self.parse_statement()
        return ast.For(keyword.span.to(body.span), init, condition, step, body)

    def parse_break_continue(self) -> ast.Stmt:
        keyword = self.advance()
        levels = 1
        if self.tok.kind == "NUMBER":
            number = self.advance()
            if number.value.denominator != 1 or number.value < 1:
                self.sink.error(f"'{keyword.text}' level must be a positive integer", number.span)
            else:
                levels = int(min(number.value, 1000))
        end = self.expect(";", f"after '{keyword.text}'")
        node_class = ast.Break if keyword.text == "break" else ast.Continue
        return node_class(keyword.span.to(end.span), levels)

    def parse_return(self) -> ast.Return:
        keyword = self.advance()
        value = None if self.check(";") else self.parse_expr()
        end = self.expect(";", "after 'return'")
        return ast.Return(keyword.span.to(end.span), value)

    def parse_paren_args(self, keyword: str) -> tuple[list[ast.Expr], Token]:
        self.expect("(", f"after '{keyword}'")
        args: list[ast.Expr] = []
        if not self.check(")"):
            args.append(self.parse_expr())
            while self.match(","):
                args.append(self.parse_expr())
        close = self.expect(")", f"to close the '{keyword}' arguments")
        return args, close

    def parse_illuminance(self) -> ast.Illuminance:
        keyword = self.advance()
        args, close = self.parse_paren_args("illuminance")
        category = None
        if args and isinstance(args[0], ast.StringLit):
            category = args.pop(0)
        if len(args) not in (1, 3):
            self.sink.error("illuminance takes (position) or (position, axis, angle), optionally "
                            "preceded by a category string", keyword.span.to(close.span))
            args = (args + [None, None, None])[:3]
            if args[0] is None:
                args[0] = ast.ErrorExpr(keyword.span)
        body = self.parse_statement()
        axis, angle = (args[1], args[2]) if len(args) == 3 else (None, None)
        return ast.Illuminance(keyword.span.to(body.span), category, args[0], axis, angle, body)

    def parse_illuminate(self) -> ast.Illuminate:
        keyword = self.advance()
        args, close = self.parse_paren_args("illuminate")
        if len(args) not in (1, 3):
            self.sink.error("illuminate takes (position) or (position, axis, angle)",
                            keyword.span.to(close.span))
            args = (args + [None, None, None])[:3]
            if args[0] is None:
                args[0] = ast.ErrorExpr(keyword.span)
        body = self.parse_statement()
        axis, angle = (args[1], args[2]) if len(args) == 3 else (None, None)
        return ast.Illuminate(keyword.span.to(body.span), args[0], axis, angle, body)

    def parse_solar(self) -> ast.Solar:
        keyword = self.advance()
        args, close = self.parse_paren_args("solar")
        if len(args) not in (0, 2):
            self.sink.error("solar takes () or (axis, angle)", keyword.span.to(close.span))
            args = []
        body = self.parse_statement()
        axis, angle = (args[0], args[1]) if len(args) == 2 else (None, None)
        return ast.Solar(keyword.span.to(body.span), axis, angle, body)

    # ------------------------------------------------------------------
    # expressions
    def parse_expr(self) -> ast.Expr:
        self.enter(self.tok.span)
        try:
            condition = self.parse_binary(1)
            if self.match("?"):
                if_true = self.parse_expr()
                self.expect(":", "in the '?:' expression")
                if_false = self.parse_expr()
                node = ast.Conditional(condition.span.to(if_false.span), condition, if_true, if_false)
                return self.finish(node, condition, if_true, if_false)
            return condition
        finally:
            self.leave()

    def parse_binary(self, min_precedence: int) -> ast.Expr:
        left = self.parse_unary()
        while True:
            token = self.tok
            precedence = BINARY_PRECEDENCE.get(token.text) if token.kind == "OP" else None
            if precedence is None or precedence < min_precedence:
                return left
            self.advance()
            right = self.parse_binary(precedence + 1)
            left = self.finish(ast.Binary(left.span.to(right.span), token.text, left, right), left, right)

    def parse_unary(self) -> ast.Expr:
        token = self.tok
        if token.kind == "OP" and token.text in ("-", "+", "!"):
            self.advance()
            self.enter(token.span)
            try:
                operand = self.parse_unary()
            finally:
                self.leave()
            return self.finish(ast.Unary(token.span.to(operand.span), token.text, operand), operand)
        return self.parse_postfix()

    def parse_postfix(self) -> ast.Expr:
        expr = self.parse_primary()
        while self.check("["):
            self.advance()
            index = self.parse_expr()
            close = self.expect("]", "to close the index")
            expr = self.finish(ast.Index(expr.span.to(close.span), expr, index), expr, index)
        return expr

    def parse_args_until(self, closer: str, what: str) -> tuple[list[ast.Expr], Token]:
        """``a, b, ...`` up to ``closer``; a bad argument is reported and
        skipped up to its ',' or the closer (an ErrorExpr takes its place)."""
        args: list[ast.Expr] = []
        if not self.check(closer):
            while True:
                start = self.tok.span
                try:
                    args.append(self.parse_expr())
                except ParseError:
                    if self.sync_to((",", closer)) is None:
                        raise
                    args.append(ast.ErrorExpr(start))
                if not self.match(","):
                    break
        close = self.expect(closer, f"to close the {what}")
        return args, close

    def parse_primary(self) -> ast.Expr:
        token = self.tok
        if token.kind == "NUMBER":
            self.advance()
            return self.finish(ast.NumberLit(token.span, token.text, token.value))
        if token.kind == "STRING":
            self.advance()
            return self.finish(ast.StringLit(token.span, token.value))
        if token.kind == "IDENT":
            self.advance()
            if self.check("("):
                self.advance()
                args, close = self.parse_args_until(")", f"arguments of '{token.text}'")
                return self.finish(ast.Call(token.span.to(close.span), token.text, token.span, args), *args)
            return self.finish(ast.Name(token.span, token.text))
        if token.kind == "OP" and token.text == "(":
            self.advance()
            inner = self.parse_expr()
            if self.check(","):                        # (a, b, c): an untyped triple
                self.advance()
                rest, close = self.parse_args_until(")", "parenthesised list")
                elements = [inner] + rest
                return self.finish(ast.Tuple(token.span.to(close.span), elements), *elements)
            self.expect(")", "to close the parenthesis")
            return inner
        if token.kind == "OP" and token.text == "{":
            self.advance()
            elements, close = self.parse_args_until("}", "array literal")
            return self.finish(ast.ArrayLit(token.span.to(close.span), elements), *elements)
        if token.kind == "KEYWORD" and token.text in (TYPE_WORDS | ATTRIBUTE_WORDS):
            return self.parse_constructor_or_cast()
        if token.kind == "KEYWORD" and token.text in (DETAIL_WORDS | {"output"}):
            self.sink.error(f"'{token.text}' can only start a declaration", token.span)
            raise ParseError()
        self.sink.error(f"expected an expression, found {self.describe(token)}", token.span)
        raise ParseError()

    def parse_constructor_or_cast(self) -> ast.Expr:
        start = self.tok.span
        attributes = []
        while self.tok.kind == "KEYWORD" and self.tok.text in ATTRIBUTE_WORDS:
            attributes.append(self.advance().text)
        spec = self.parse_basetype("a type name")
        while self.tok.kind == "KEYWORD" and self.tok.text in ATTRIBUTE_WORDS:
            attributes.append(self.advance().text)
        spec.attributes = tuple(attributes)
        spec.span = start.to(self.tokens[self.pos - 1].span)
        space = None
        if self.tok.kind == "STRING":
            space = self.advance().value
        if self.check("("):
            self.advance()
            args, close = self.parse_args_until(")", f"'{spec.base}' constructor")
            return self.finish(ast.Constructor(start.to(close.span), spec, space, args), *args)
        operand = self.parse_unary()
        return self.finish(ast.Cast(start.to(operand.span), spec, space, operand), operand)


class _QuietAfterLexicalErrors:
    """Sink wrapper: a syntax error in a statement that already holds a lexical
    error (e.g. the '@' in `a = 1 @ 2;`) is a follow-on error and is dropped."""

    def __init__(self, sink: DiagnosticSink, lexical_errors: list, parser: "Parser"):
        self._sink = sink
        self._lexical_errors = lexical_errors
        self._parser = parser

    def error(self, message, span, notes=None):
        if span is not None and self._lexical_errors:
            start = self._parser.statement_start
            index = bisect.bisect_left(self._lexical_errors, start)
            if index < len(self._lexical_errors) and self._lexical_errors[index] <= span.order:
                return None
        return self._sink.error(message, span, notes)

    def warning(self, message, span, notes=None):
        return self._sink.warning(message, span, notes)


def parse_tokens(tokens: list[Token], sink: DiagnosticSink, lexical_errors: list = ()) -> ast.Program:
    """Parse a token list.  `lexical_errors`: the places (``Span.order``) where
    the lexer reported errors, so that follow-on syntax errors there are not
    reported twice."""
    return Parser(tokens, sink, lexical_errors).parse_program()
