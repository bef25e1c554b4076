"""Parsing: the constructs of the language, precedence, layout, positions, errors."""

from __future__ import annotations

import pytest

from apacc.errors import SourceError
from apacc.frontend import ast, parse
from apacc.frontend.ast import Binary, Call, Index, Member, Name, Neg, Number


def expr(text: str) -> ast.Expr:
    (stmt,) = parse(f"x = {text}\n").body
    return stmt.value


def n(v: float) -> Number:
    return Number(float(v))


@pytest.mark.parametrize("text, tree", [
    ("a + b*c", Binary("+", Name("a"), Binary("*", Name("b"), Name("c")))),
    ("a - b - c", Binary("-", Binary("-", Name("a"), Name("b")), Name("c"))),
    ("a - (b - c)", Binary("-", Name("a"), Binary("-", Name("b"), Name("c")))),
    ("-a*b", Binary("*", Neg(Name("a")), Name("b"))),
    ("-d[3]", Neg(Index(Name("d"), (n(3),)))),
    ("a/2*b", Binary("*", Binary("/", Name("a"), n(2)), Name("b"))),
    ("A[i]'*v", Binary("*", Call("transpose", (Index(Name("A"), (Name("i"),)),)), Name("v"))),
    ("w[i-1].x", Member(Index(Name("w"), (Binary("-", Name("i"), n(1)),)), "x")),
    ("M[1, 2]", Index(Name("M"), (n(1), n(2)))),
    ("I[2][1, 1]", Index(Index(Name("I"), (n(2),)), (n(1), n(1)))),
    ("vec3(0, 0, 1)", Call("vec3", (n(0), n(0), n(1)))),
    ("mat3(1, 2, 3,\n 4, 5, 6,\n 7, 8, 9,)", Call("mat3", tuple(n(i) for i in range(1, 10)))),
    ("1.8e-3", n(1.8e-3)),
    ("2E+2", n(200)),
    ("(a, b,)", ast.Tuple((Name("a"), Name("b")))),
    ("(a,)", ast.Tuple((Name("a"),))),
    ("f()", Call("f", ())),
])
def test_expressions(text, tree):
    assert expr(text) == tree


def test_statements():
    text = """\
# comment line
const d[1..6] = (0.67183, 0, 0.15005,   # continued inside brackets
                 0.4318, 0, 0)
const g = 9.81
input q[1..6], k
output tau[1..6]
vec3 w[0..6], wd[0..6]
def rot(c, s) = mat3(c, -s, 0, s, c, 0, 0, 0, 1)
def block(x):
    y = x*2
    return y

for i in 1..6:
    tau[i] = q[i] \\
        + k  @eq13
for j in 6..1: w[j] = z
"""
    p = parse(text)
    kinds = [type(s).__name__ for s in p.body]
    assert kinds == ["ConstDecl", "ConstDecl", "InputDecl", "OutputDecl", "FamilyDecl", "Def",
                     "Def", "For", "For"]
    loop = p.body[7]
    assert loop.var == "i" and loop.body[0].tag == "eq13" and loop.body[0].indices == (Name("i"),)
    assert p.body[8].lo == n(6) and p.body[8].hi == n(1)
    assert p.body[5].body == (ast.Return(p.body[5].body[0].value),)
    assert [type(s).__name__ for s in p.body[6].body] == ["Assign", "Return"]
    assert p.body[4] == ast.FamilyDecl("vec3", (
        ast.DeclItem("w", ast.Range(n(0), n(6))), ast.DeclItem("wd", ast.Range(n(0), n(6)))))


def test_positions_are_one_based_and_cover_the_text():
    p = parse("input q\n\nx = q + 2*q\n")
    assign = p.body[1]
    assert (assign.pos.line, assign.pos.col) == (3, 1)
    assert (assign.value.pos.line, assign.value.pos.col, assign.value.pos.end_col) == (3, 5, 12)
    assert (assign.value.right.pos.col, assign.value.right.pos.end_col) == (9, 12)


def test_crlf_tabs_and_no_final_newline():
    p = parse("for i in 1..2:\r\n\tx[i] = 1\r\ny = 2")
    assert len(p.body) == 2 and len(p.body[0].body) == 1


def test_empty_and_comment_only_files():
    assert parse("").body == ()
    assert parse("# nothing\n\n   # still nothing\n").body == ()


def test_positions_do_not_take_part_in_equality():
    assert parse("x = a+b\n") == parse("x   =   a + b   # same tree\n")


def test_every_syntax_error_is_reported_at_once():
    with pytest.raises(SourceError) as e:
        parse("x = 1 +\ny = (2\nz = 3\nfor i in 1..2\n    w = 1\nq = )\n", "bad.apl")
    lines = [d.line for d in e.value.diagnostics]
    assert lines == [1, 3, 4, 6]
    assert e.value.message.count(": error: ") == 4
    assert e.value.message.startswith("bad.apl:1:8: error: expected an expression")


def test_keywords_are_not_names():
    with pytest.raises(SourceError, match="found 'for'"):
        parse("x = for\n")
