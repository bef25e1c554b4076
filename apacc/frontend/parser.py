"""Source text -> `ast.Module`, with every syntax error of the file (language.md, "Syntax").

Three steps:

1. Lexing with lark's basic lexer (grammar.lark).  A character no token starts with is
   reported and blanked out, and the text lexed again, so one stray `$` is one error.
2. `_indent`: Python's block rules on the token stream -- newlines inside brackets are
   dropped, a deeper indentation after a newline opens a block (_INDENT), a shallower one
   closes blocks (_DEDENT).
3. LALR parsing through lark's interactive parser.  At every statement boundary the
   parser state is saved; on an unexpected token the error is reported, the state
   restored, and the rest of the offending statement (with any block it opens) skipped,
   so the next statement is parsed afresh.  An error right after such a restart, or on
   a line with a lexical error, is a consequence of the first and is not reported.

Syntax errors stop the compilation before semantic analysis (an error there would mostly
repeat a syntax error).  `to_ast` turns lark's tree into `ast` nodes carrying positions,
with an explicit stack (no recursion per nesting level); it reports an expression nested
deeper than `MAX_NESTING` (a sum of 1,000 terms is 1,000 levels: the later compiler stages
recurse over expressions) and a number literal that overflows float64 (docs/isa.md,
"Limits").  A source of more than `MAX_STATEMENTS` lines of code, `MAX_TOKENS` tokens or with a line
longer than `MAX_LINE` is refused while lexing, before any costly stage (bench/scale.py).
"""

from __future__ import annotations

import hashlib
import math
import sys
from functools import cache
from importlib.resources import files

import lark
from lark import Token
from lark.exceptions import UnexpectedCharacters, UnexpectedToken

from apacc.cachedir import cache_dir, write_whole
from apacc.diagnostics import Diagnostics
from apacc.frontend import ast

OPEN = {"LPAR", "LSQB"}
CLOSE = {"RPAR", "RSQB"}
MAX_LEX_ERRORS = 100
MAX_NESTING = 1000
MAX_TOKENS = 1_000_000
MAX_LINE = 10_000
MAX_STATEMENTS = 10_000  # lines holding code; the PM holds 1,024 words

# Terminal sets that read better as one phrase in "expected ..." messages.
STATEMENT_KEYWORDS = {"CONST", "INPUT", "OUTPUT", "FOR", "DEF", "RETURN", "SCALAR", "STATE",
                      "EVERY", "REPEAT"}
STATEMENT_START = {"CONST", "INPUT", "OUTPUT", "FOR", "DEF", "RETURN", "NAME", "SCALAR",
                   "VEC3", "MAT3", "STATE", "EVERY", "REPEAT"}
EXPRESSION_START = {"NAME", "NUMBER", "LPAR", "MINUS", "VEC3", "MAT3", "SUM"}
OPERATORS = {"PLUS", "MINUS", "STAR", "SLASH", "LSQB", "DOT", "QUOTE"}
DESCRIPTIONS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "TAG": "an equation tag",
    "UPDATE": "':='",
    "_NL": "end of line",
    "_INDENT": "an indented block",
    "_DEDENT": "the end of the block",
    "$END": "end of file",
}


@cache
def _lark() -> lark.Lark:
    """The LALR parser of grammar.lark.  Building its tables costs a quarter of a second,
    so the built parser is kept in the grammar cache (apacc/cachedir.py), in a file named
    by the SHA-256 of the grammar text and the lark and Python versions; a file that
    cannot be read or loaded is built again and replaced."""
    grammar = files("apacc.frontend").joinpath("grammar.lark").read_text()
    folder = cache_dir("grammar")
    path = None
    if folder is not None:
        key = hashlib.sha256(f"{lark.__version__} {sys.version_info[:2]}\n{grammar}".encode())
        path = folder / f"{key.hexdigest()}.lark"
        try:
            with path.open("rb") as f:
                return lark.Lark.load(f)
        except Exception:  # noqa: BLE001 -- missing, truncated or foreign: build it anew
            pass
    parser = lark.Lark(grammar, parser="lalr", lexer="basic", propagate_positions=True,
                       maybe_placeholders=True)
    if path is not None:
        write_whole(path, parser.save)
    return parser


def parse_into(text: str, diags: Diagnostics) -> ast.Module | None:
    """Parse `text`; report syntax errors to `diags`; the program, or None after errors."""
    long = next((n for n, line in enumerate(text.split("\n"), 1) if len(line) > MAX_LINE), 0)
    if long:
        diags.error(f"line of more than {MAX_LINE} characters (docs/isa.md, 'Limits')", long,
                    1, hint="split long expressions into statements with local variables")
        return None
    tokens, opens = _indent(_lex(text, diags), diags)
    bad_lines = {d.line for d in diags.errors}
    tree = _parse_tokens(tokens, opens, bad_lines, diags)
    if tree is None or diags.errors:
        return None
    program = to_ast(tree, diags)
    return None if diags.errors else program


# ---- lexing ------------------------------------------------------------------------------


def _lex(text: str, diags: Diagnostics) -> list[Token]:
    """The tokens of `text`; a character no token starts with is reported and skipped, and
    lexing resumes just after it (the tokens after it shifted to their place in `text`)."""
    if not text.endswith("\n"):
        text += "\n"
    tokens: list[Token] = []
    lines_of_code = 0
    start, line, col = 0, 1, 1  # where the piece being lexed starts in `text`
    for _ in range(MAX_LEX_ERRORS):
        piece = text[start:] if start else text
        try:
            for tok in _lark().lex(piece):
                if tok.type == "_NL" and tokens and tokens[-1].type != "_NL":
                    lines_of_code += 1
                    if lines_of_code > MAX_STATEMENTS:
                        diags.error(f"the source has more than {MAX_STATEMENTS} lines of code "
                                    "(docs/isa.md, 'Limits'); the PM holds 1,024 words",
                                    _placed(tok.line) + line - 1, 1)
                        return []
                tokens.append(_shifted(tok, start, line, col) if start else tok)
                if len(tokens) > MAX_TOKENS:
                    diags.error(f"the source has more than {MAX_TOKENS} tokens (docs/isa.md, "
                                "'Limits')", _placed(tok.line) + line - 1, 1)
                    return []
            return tokens
        except UnexpectedCharacters as e:
            ch = piece[_placed(e.pos_in_stream)]
            at_line = e.line + line - 1
            at_col = e.column + col - 1 if e.line == 1 else e.column
            diags.error(f"unexpected character {ch!r}", at_line, at_col, hint=_char_hint(ch))
            start += _placed(e.pos_in_stream) + 1
            line, col = at_line, at_col + 1
    diags.error(f"more than {MAX_LEX_ERRORS} unexpected characters; the rest of the file "
                "is not read", line, col)
    return []


def _shifted(tok: Token, start: int, line: int, col: int) -> Token:
    """`tok`, lexed from text[start:] (which begins at `line`:`col`), placed in the text."""
    first = tok.line == 1
    end_first = tok.end_line == 1
    column, end_column = _placed(tok.column), _placed(tok.end_column)
    return Token(tok.type, tok.value, _placed(tok.start_pos) + start,
                 _placed(tok.line) + line - 1, column + col - 1 if first else column,
                 _placed(tok.end_line) + line - 1,
                 end_column + col - 1 if end_first else end_column,
                 _placed(tok.end_pos) + start)


def _placed(field: int | None) -> int:
    """A position field of a token the lexer made: lark types them Optional (a Token can be
    built without a position), the lexer sets every one."""
    assert field is not None
    return field


def _char_hint(ch: str) -> str:
    if ch in "^":
        return "there is no power operator; write x*x"
    if ch in "{}":
        return "blocks are marked by indentation, as in Python"
    if ch == ";":
        return "write one statement per line"
    return ""


def _indent(tokens: list[Token], diags: Diagnostics) -> tuple[list[Token], list[Token | None]]:
    """Python's INDENT/DEDENT rules; newlines inside ( ) and [ ] join lines, unless the
    next line starts with a keyword no expression contains (then a bracket was left open).

    Returns the tokens and, for each and for the end of the file after them, the innermost
    bracket open there (for 'not closed' hints).  `levels` holds (indentation,
    opened-a-block); a line that dedents to no outer level is reported and kept in the
    block it dedented to, as a level that opened none."""
    out: list[Token] = []
    opens: list[Token | None] = []
    brackets: list[Token] = []

    def put(tok: Token) -> None:
        out.append(tok)
        opens.append(brackets[-1] if brackets else None)

    levels = [(0, False)]
    for k, tok in enumerate(tokens):
        if k == 0 and tok.type != "_NL" and _placed(tok.column) > 1:
            levels.append((_placed(tok.column) - 1, True))
            put(Token.new_borrow_pos("_INDENT", "", tok))
        if tok.type != "_NL":
            put(tok)
            if tok.type in OPEN:
                brackets.append(tok)
            elif tok.type in CLOSE and brackets:
                brackets.pop()
            continue
        if brackets:
            if k + 1 >= len(tokens) or tokens[k + 1].type not in STATEMENT_KEYWORDS:
                continue
            put(tok)
            brackets.clear()
        else:
            put(tok)
        indent = len(tok.value.rsplit("\n", 1)[1].expandtabs(8))  # the last line's blanks
        if indent > levels[-1][0]:
            levels.append((indent, True))
            put(_marker("_INDENT", tok))
            continue
        while indent < levels[-1][0]:
            if levels.pop()[1]:
                put(_marker("_DEDENT", tok))
        if indent != levels[-1][0]:
            diags.error("unindent does not match any outer indentation level",
                        _placed(tok.end_line), _placed(tok.end_column))
            levels.append((indent, False))
    for _, opened in levels[1:]:
        if opened:
            put(_marker("_DEDENT", tokens[-1]))
    opens.append(brackets[-1] if brackets else None)
    return out, opens


def _marker(kind: str, after: Token) -> Token:
    """An empty _INDENT or _DEDENT token just after `after`."""
    return Token(kind, "", after.end_pos, after.end_line, after.end_column,
                 after.end_line, after.end_column, after.end_pos)


# ---- parsing with recovery ---------------------------------------------------------------


def _parse_tokens(tokens: list[Token], opens: list[Token | None], bad_lines: set[int],
                  diags: Diagnostics) -> lark.Tree | None:
    """Parse with recovery; errors on `bad_lines` (lines with a lexical error) or right
    after a restart are consequences and not reported."""
    parser = _lark().parse_interactive()
    saved, saved_k = parser.copy(deepcopy_values=False), 0
    fresh = False  # just restarted after an error
    k = 0
    while k < len(tokens):
        tok = tokens[k]
        if diags.full:
            diags.stop(_placed(tok.line))
            return None
        try:
            parser.feed_token(tok)
        except UnexpectedToken:
            if not fresh and tok.line not in bad_lines:
                expected = _acceptable(saved, tokens[saved_k:k])
                at_end = all(t.type == "_DEDENT" for t in tokens[k:])
                shown = Token.new_borrow_pos("$END", "", tok) if at_end else tok
                _report(expected, shown, _before(tokens, k), opens[k], diags)
            parser = saved.copy(deepcopy_values=False)
            if tok.type != "_DEDENT" or fresh:  # a block's end is kept: it ends the block
                k = _skip_statement(tokens, k)
            saved_k = k
            fresh = True
            continue
        fresh = False
        k += 1
        if tok.type in ("_NL", "_INDENT", "_DEDENT"):
            saved, saved_k = parser.copy(deepcopy_values=False), k
    last = tokens[-1] if tokens else None
    try:
        return parser.feed_eof(last)
    except UnexpectedToken as e:
        if not fresh:
            expected = _acceptable(saved, tokens[saved_k:])
            _report(expected, e.token, _before(tokens, len(tokens)), opens[-1], diags)
        return None


def _before(tokens: list[Token], k: int) -> Token | None:
    """The last token before tokens[k] that is text, not layout."""
    for tok in reversed(tokens[:k]):
        if tok.type not in ("_NL", "_INDENT", "_DEDENT"):
            return tok
    return None


def _acceptable(saved, fed: list[Token]) -> set[str]:
    """The terminals the parser accepts after `fed` (replayed from a saved state): LALR's
    error state knows only its lookaheads, lark's `accepts` tries each terminal."""
    parser = saved.copy(deepcopy_values=False)
    for tok in fed:
        parser.feed_token(tok)
    return set(parser.accepts())


def _skip_statement(tokens: list[Token], k: int) -> int:
    """Index after the statement containing tokens[k], and after a block it opens."""
    if tokens[k].type == "_INDENT":
        return _skip_block(tokens, k)
    if tokens[k].type == "_DEDENT":
        return k + 1
    while k < len(tokens) and tokens[k].type != "_NL":
        k += 1
    k += 1
    if k < len(tokens) and tokens[k].type == "_INDENT":
        k = _skip_block(tokens, k)
    return k


def _skip_block(tokens: list[Token], k: int) -> int:
    depth = 0
    while k < len(tokens):
        if tokens[k].type == "_INDENT":
            depth += 1
        elif tokens[k].type == "_DEDENT":
            depth -= 1
            if depth == 0:
                return k + 1
        k += 1
    return k


def _report(expected_names: set[str], tok: Token, prev: Token | None,
            open_bracket: Token | None, diags: Diagnostics) -> None:
    found = _describe_token(tok)
    if tok.type == "_INDENT":
        diags.error("unexpected indentation", _placed(tok.line), _placed(tok.column),
                    hint="a block is indented only after a line that ends in ':'")
        return
    expected = _describe_expected(expected_names)
    hint = ""
    if tok.type == "STAR" and prev is not None and prev.type == "STAR":
        hint = "there is no power operator; write x*x"
    elif open_bracket is not None and (open_bracket.line != tok.line
                                       or tok.type in ("_NL", "$END")):
        hint = f"the {open_bracket.value!r} at line {open_bracket.line} is not closed"
    elif tok.type == "NAME" and prev is not None and prev.type == "NAME" and prev.line == tok.line:
        hint = "two names in a row: is an operator or ',' missing?"
    line, col = tok.line or 1, tok.column or 1
    width = max(1, len(tok.value)) if tok.type not in ("_NL", "$END") else 1
    if tok.type in ("_NL", "$END", "_DEDENT") and prev is not None:
        line, col, width = _placed(prev.end_line), _placed(prev.end_column), 1
    diags.error(f"expected {expected}, found {found}", line, col, hint=hint, width=width)


def _describe_token(tok: Token) -> str:
    if tok.type in ("NAME", "NUMBER", "TAG"):
        return f"{DESCRIPTIONS[tok.type].split(' ', 1)[1]} {tok.value!r}"
    if tok.type in DESCRIPTIONS:
        return DESCRIPTIONS[tok.type]
    return repr(tok.value)


def _describe_expected(names: set[str]) -> str:
    if "EQUAL" in names:
        names = names - {"UPDATE"}  # `x := ...` is the rarer form of `x = ...`
    phrases = []
    if STATEMENT_START <= names:
        names -= STATEMENT_START
        phrases.append("a statement")
    if EXPRESSION_START <= names:
        names -= EXPRESSION_START
        phrases.append("an expression")
    if OPERATORS <= names:
        names -= OPERATORS
        phrases.append("an operator")
    phrases += sorted(_describe_terminal(n) for n in names)
    if not phrases:
        return "nothing"
    if len(phrases) == 1:
        return phrases[0]
    return ", ".join(phrases[:-1]) + " or " + phrases[-1]


def _describe_terminal(name: str) -> str:
    if name in DESCRIPTIONS:
        return DESCRIPTIONS[name]
    pattern = _lark().get_terminal(name).pattern
    return repr(pattern.value) if pattern.type == "str" else name.lower()


# ---- lark tree -> ast --------------------------------------------------------------------


def _at(meta) -> ast.Pos:
    if getattr(meta, "empty", True):
        return ast.NOWHERE
    return ast.Pos(meta.line, meta.column, meta.end_line, meta.end_column)


def _tok(tok: Token) -> ast.Pos:
    return ast.Pos(_placed(tok.line), _placed(tok.column), _placed(tok.end_line),
                   _placed(tok.end_column))


def _short(tok: Token) -> str:
    text = str(tok)
    return text if len(text) <= 40 else text[:20] + "..." + text[-10:]


class _ToAst:
    """One method per grammar rule or alias, each taking the node's position (lark's
    `meta`) and its built children and returning the `ast` node it names (`to_ast` calls
    them bottom-up)."""

    def __init__(self, diags: Diagnostics):
        self.diags = diags

    def start(self, meta, children):
        return ast.Module(tuple(children), pos=_at(meta))

    def const_decl(self, meta, children):
        name, rng, value = children
        return ast.ConstDecl(str(name), rng, value, pos=_at(meta))

    def input_decl(self, meta, children):
        return ast.InputDecl(tuple(children), pos=_at(meta))

    def output_decl(self, meta, children):
        return ast.OutputDecl(tuple(children), pos=_at(meta))

    def family_decl(self, meta, children):
        kind, *items = children
        return ast.FamilyDecl(str(kind), tuple(items), pos=_at(meta))

    def decl_item(self, meta, children):
        name, rng = children
        return ast.DeclItem(str(name), rng, pos=_at(meta))

    def range(self, meta, children):
        lo, hi = children
        return ast.Range(lo, hi, pos=_at(meta))

    def range2(self, meta, children):
        lo, hi, lo2, hi2 = children
        return ast.Range(lo, hi, pos=_at(meta), cols=(lo2, hi2))

    def sum_over(self, meta, children):
        var, lo, hi, body = children
        return ast.Sum(str(var), lo, hi, body, pos=_at(meta))

    def assign(self, meta, children):
        return _binding(ast.Assign, meta, children)

    def state_decl(self, meta, children):
        item, value = children
        return ast.StateDecl(item.name, item.range, value, pos=_at(meta))

    def update(self, meta, children):
        return _binding(ast.Update, meta, [
            c for c in children if not (isinstance(c, Token) and c.type == "UPDATE")])

    def every_stmt(self, meta, children):
        clock, body = children
        return ast.Every(str(clock), body, pos=_at(meta))

    def repeat_stmt(self, meta, children):
        count, body = children
        return ast.Repeat(count, body, pos=_at(meta))

    def return_stmt(self, meta, children):
        return ast.Return(children[0], pos=_at(meta))

    def for_stmt(self, meta, children):
        var, lo, hi, body = children
        return ast.For(str(var), lo, hi, body, pos=_at(meta))

    def def_stmt(self, meta, children):
        name, params, body = children
        if not isinstance(body, tuple):
            body = (ast.Return(body, pos=body.pos),)
        return ast.Def(str(name), params or (), body, pos=_at(meta))

    def params(self, meta, children):
        return tuple(str(c) for c in children)

    def suite(self, meta, children):
        return tuple(children)

    def args(self, meta, children):
        return tuple(children)

    def add(self, meta, children):
        return ast.Binary("+", children[0], children[1], pos=_at(meta))

    def sub(self, meta, children):
        return ast.Binary("-", children[0], children[1], pos=_at(meta))

    def mul(self, meta, children):
        return ast.Binary("*", children[0], children[1], pos=_at(meta))

    def div(self, meta, children):
        return ast.Binary("/", children[0], children[1], pos=_at(meta))

    def neg(self, meta, children):
        return ast.Neg(children[0], pos=_at(meta))

    def index(self, meta, children):
        base, *indices = children
        return ast.Index(base, tuple(indices), pos=_at(meta))

    def member(self, meta, children):
        base, name = children
        return ast.Member(base, str(name), pos=_at(meta))

    def transpose(self, meta, children):
        return ast.Call("transpose", (children[0],), pos=_at(meta))

    def number(self, meta, children):
        tok = children[0]
        value = float(tok)
        if not math.isfinite(value):
            self.diags.error(f"the number {_short(tok)} is too large even for float64",
                             tok.line, tok.column, width=len(tok),
                             hint="the APAC's float32 holds magnitudes up to 3.4028235e+38")
        return ast.Number(value, pos=_tok(tok))

    def name(self, meta, children):
        return ast.Name(str(children[0]), pos=_tok(children[0]))

    def call(self, meta, children):
        func, args = children
        return ast.Call(str(func), args or (), pos=_at(meta))

    def tuple(self, meta, children):
        return ast.Tuple(tuple(children), pos=_at(meta))


def to_ast(tree: lark.Tree, diags: Diagnostics) -> ast.Module | None:
    """lark's parse tree of `start` -> `ast.Module`, bottom-up with an explicit stack;
    None (with an error in `diags`) when the tree is deeper than MAX_NESTING."""
    builder = _ToAst(diags)
    # Post-order walk: (tree, built children so far); `results` holds (node, depth).
    stack: list[tuple[lark.Tree, int]] = [(tree, -1)]
    results: list[tuple[object, int]] = []
    while stack:
        node, state = stack.pop()
        if state < 0:  # first visit: come back once the subtrees are built
            stack.append((node, len(results)))
            stack.extend((c, -1) for c in reversed(node.children) if isinstance(c, lark.Tree))
            continue
        built, depth = [], 0
        subtrees = results[state:]
        del results[state:]
        it = iter(subtrees)
        for c in node.children:
            if isinstance(c, lark.Tree):
                value, d = next(it)
                built.append(value)
                depth = max(depth, d)
            else:
                built.append(c)
        depth += 1
        if depth > MAX_NESTING:
            line, col = (node.meta.line, node.meta.column) if not node.meta.empty else (0, 1)
            diags.error(f"expression nested more than {MAX_NESTING} levels deep (docs/isa.md, "
                        "'Limits')", line, col,
                        hint="split it into statements with local variables")
            return None
        method = getattr(builder, str(node.data), None)
        value = method(node.meta, built) if method else lark.Tree(node.data, built, node.meta)
        results.append((value, depth))
    module = results[0][0]
    assert isinstance(module, ast.Module)  # made by the builder's start()
    return module


def _binding(cls, meta, children):
    """An `ast.Assign` or `ast.Update` from its children: name, indices, value, tag."""
    name, *rest = children
    tag = rest.pop()
    value = rest.pop()
    return cls(str(name), tuple(rest) or None, value, str(tag)[1:] if tag else None,
               pos=_at(meta))
