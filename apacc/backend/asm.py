"""The APAC assembler: assembly text -> `Image` (docs/isa.md, "Assembly syntax").

One instruction a line, parts joined by `|`; `;` or `#` starts a comment; `name:` defines a
label (case-sensitive) for the next word.  Type-1 parts are `rD = rA + rB` and
`rD = rA * rB`; type-2 parts are `rX = ib`, `ob = rY` and one sequencing part (`goto L`,
`call L`, `ret`, `halt`, each with an optional `if COND` / `if !COND`; `loop L`; `lc = N`);
`nop` is the all-zero type-2 word.  `.data` appends float32 words (rounded to nearest, as
the host sends them: `apacc.arith.words`) to the init stream, `.word` raw 32-bit words.

The assembler works in two passes over the lines: the first parses every line and gives
each instruction line its address (a line with errors still takes its address, so one
mistake does not shift every later label); the second resolves labels and encodes the
words with `apacc.backend.encoding`.  Every problem of the file is collected in a
`Diagnostics` and raised at the end as one `SourceError`.  It checks words, not timing:
bus conflicts and double writes are the simulator's to report.
"""

from __future__ import annotations

import difflib
import hashlib
import math
import re
from dataclasses import dataclass, field

import numpy as np

from apacc import __version__
from apacc.arith import words as float_words
from apacc.backend.encoding import COND_NAMES, AluOp, Cond, Seq, Type1, Type2, encode
from apacc.backend.image import Image
from apacc.diagnostics import Diagnostics
from apacc.errors import EncodingError
from apacc.machine import APAC, Machine

MAX_LINE = 10_000
"""Characters a line may hold (docs/isa.md, "Limits"): an instruction needs under a hundred,
and a longer line is refused before it is split into tokens, so a file of one huge line
costs no more than its reading."""

_TOKEN = re.compile(r"\s*(?:(?P<word>[A-Za-z0-9_.]+)|(?P<punct>[=+*!|,:\-])|(?P<bad>\S))")
_LABEL = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_.]*)\s*:")
_DIRECTIVE = re.compile(r"\s*(\.[A-Za-z]+)")
_REGISTER = re.compile(r"r(0|[1-9][0-9]*)")
_NUMBER = re.compile(r"0[xX][0-9A-Fa-f]+|[0-9]+")
_MAX_DIGITS = 24  # a longer integer is out of range of every field: not converted at all
_CONDITIONS = {name: cond for cond, name in COND_NAMES.items()}
_SEQ_KEYWORDS = {"goto": Seq.JUMP, "call": Seq.CALL, "ret": Seq.RETURN, "halt": Seq.HALT,
                 "loop": Seq.LOOP, "lc": Seq.LOAD_LC}
_FORMS_HINT = ("a part is one of: rD = rA + rB, rD = rA * rB, rX = ib, ob = rY, goto L, "
               "call L, ret, halt, loop L, lc = N, nop")
_TYPE1 = frozenset({"add", "mul"})
_KIND_LIMIT_HINTS = {
    "add": "the AU issues one add per word",
    "mul": "the MU issues one multiply per word",
    "ib": "a word moves one IB word into the RF",
    "ob": "a word moves one register to the OB",
    "seq": "a word does one of goto, call, ret, halt, loop, lc =",
}


@dataclass(frozen=True)
class _Token:
    text: str
    col: int  # 1-based

    @property
    def width(self) -> int:
        return len(self.text)


class _PartError(Exception):
    """One diagnostic inside a part; caught by the line parser and recorded."""

    def __init__(self, message: str, token: _Token, hint: str = ""):
        super().__init__(message)
        self.message, self.token, self.hint = message, token, hint


@dataclass(frozen=True)
class _Target:
    """A branch target as written: a label name or an address."""

    label: str | None
    address: int
    token: _Token


@dataclass
class _Part:
    kind: str  # "add" | "mul" | "ib" | "ob" | "seq" | "nop"
    first: _Token
    text: str
    op: AluOp | None = None
    register: int = 0
    seq: Seq = Seq.NEXT
    cond: Cond = Cond.ALWAYS
    invert: bool = False
    target: _Target | None = None
    count: int = 0


@dataclass
class _Line:
    """One instruction line after pass 1; `parts` is empty when it did not parse."""

    number: int
    address: int
    parts: list[_Part] = field(default_factory=list)


def assemble(text: str, filename: str = "<asm>", machine: Machine = APAC) -> Image:
    """Assemble `text` into an `Image`; raise `SourceError` carrying every error of the file.

    The image's metadata holds the producer, the apacc version, the SHA-256 of the source
    and word counts; its I/O map is empty (hand-written programs have none)."""
    diag = Diagnostics(filename, text)
    labels: dict[str, tuple[int, int]] = {}  # name -> (address, line)
    lines: list[_Line] = []
    init: list[int] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        if diag.full:
            diag.stop(number)
            break
        if len(raw) > MAX_LINE:
            diag.error(f"line of more than {MAX_LINE} characters (docs/isa.md, 'Limits')",
                       number, 1)
            continue
        source = _strip_comment(raw)
        rest, names = _take_labels(source, number, len(lines), labels, diag)
        directive = _DIRECTIVE.match(source, rest)
        if directive:
            if names:
                diag.error("a label names a program address, not init-stream data", number,
                           names[0][1], "put the label on the next instruction's line",
                           len(names[0][0]))
            init.extend(_parse_directive(source, directive, number, diag))
        elif source[rest:].strip():
            line = _Line(number, len(lines))
            line.parts = _parse_instruction(source, rest, number, machine, diag)
            lines.append(line)
    if len(lines) > machine.pm_words:
        diag.error(f"program has {len(lines)} words; the PM holds {machine.pm_words}",
                   lines[machine.pm_words].number, 1,
                   f"this line would be at address {machine.pm_words}")
    pm = [] if diag.stopped_at else [_encode_line(line, labels, machine, diag)
                                      for line in lines]
    diag.items.sort(key=lambda d: (d.line, d.col))
    diag.raise_if_errors()
    type1 = sum(1 for line in lines if line.parts[0].kind in _TYPE1)
    metadata = {
        "producer": "apacc asm",
        "version": __version__,
        "source_sha256": hashlib.sha256(text.encode()).hexdigest(),
        "stats": {"words": len(pm), "type1": type1, "type2": len(pm) - type1,
                  "init_words": len(init)},
    }
    return Image(pm=tuple(pm), init=tuple(init), metadata=metadata)


def _strip_comment(raw: str) -> str:
    cut = [i for i in (raw.find(";"), raw.find("#")) if i >= 0]
    return raw[: min(cut)] if cut else raw


def _take_labels(source: str, number: int, address: int, labels: dict, diag: Diagnostics):
    """Consume the `name:` labels at the start of a line; return (position after them,
    [(name, col)])."""
    pos, names = 0, []
    while m := _LABEL.match(source, pos):
        name, col = m.group(1), m.start(1) + 1
        if _REGISTER.fullmatch(name):
            diag.error(f"'{_shown(name)}' cannot be a label", number, col,
                       "a label starts with a letter or _ and is not a register name",
                       len(name))
        elif name in labels:
            diag.error(f"duplicate label '{_shown(name)}'", number, col,
                       f"first defined on line {labels[name][1]}", len(name))
        else:
            labels[name] = (address, number)
        names.append((name, col))
        pos = m.end()
    return pos, names


def _parse_directive(source: str, m: re.Match, number: int, diag: Diagnostics) -> list[int]:
    """The init words of a `.data` or `.word` line (errors recorded, bad items skipped)."""
    name = m.group(1)
    if name not in (".data", ".word"):
        diag.error(f"unknown directive '{_shown(name)}'", number, m.start(1) + 1,
                   "directives are .data (float32 values) and .word (raw 32-bit words)",
                   len(name))
        return []
    items, out, pos = source[m.end():].split(","), [], m.end()
    if len(items) == 1 and not items[0].strip():
        diag.error(f"{_shown(name)} needs at least one value", number, m.start(1) + 1, "",
                   len(name))
        return []
    for item in items:
        text = item.strip()
        col = pos + len(item) - len(item.lstrip()) + 1
        pos += len(item) + 1
        parse = _data_word if name == ".data" else _raw_word
        word, message, hint = parse(text)
        if message:
            diag.error(message, number, col, hint, max(1, len(text)))
        else:
            out.append(word)
    return out


def _data_word(text: str) -> tuple[int, str, str]:
    """(word, error message, hint) for one `.data` value."""
    if not text:
        return 0, "missing .data value", "values are separated by single commas"
    try:
        value = float(text)
    except ValueError:
        return 0, f"bad .data number '{_shown(text)}'", ("write a decimal number such as "
                                                         "-2.5 or 1e-3")
    with np.errstate(over="ignore"):
        finite = math.isfinite(value) and bool(np.isfinite(np.float32(value)))
    if not finite:
        return 0, f"non-finite .data value '{_shown(text)}'", (
            "the APAC has no infinities or NaNs; float32 values stay below 3.4028235e+38")
    return int(float_words(value)[0]), "", ""


def _raw_word(text: str) -> tuple[int, str, str]:
    """(word, error message, hint) for one `.word` value."""
    if not _NUMBER.fullmatch(text):
        return 0, f"bad .word value '{_shown(text)}'", "write a decimal or 0x hex integer"
    word = _int(text)
    if word >= 1 << 32:
        return 0, f".word value {_shown(text)} does not fit in 32 bits", ""
    return word, "", ""


def _tokens(source: str, start: int, number: int, diag: Diagnostics) -> list[_Token] | None:
    out, pos = [], start
    while m := _TOKEN.match(source, pos):
        if m.group("bad"):
            diag.error(f"unexpected character '{m.group('bad')}'", number, m.start("bad") + 1,
                       _FORMS_HINT)
            return None
        kind = "word" if m.group("word") else "punct"
        out.append(_Token(m.group(kind), m.start(kind) + 1))
        pos = m.end()
    return out


def _parse_instruction(source: str, start: int, number: int, machine: Machine,
                       diag: Diagnostics) -> list[_Part]:
    """The parts of one instruction line, checked against each other; [] on any error."""
    tokens = _tokens(source, start, number, diag)
    if tokens is None:
        return []
    groups: list[list[_Token]] = [[]]
    bars: list[_Token] = []
    for tok in tokens:
        if tok.text == "|":
            groups.append([])
            bars.append(tok)
        else:
            groups[-1].append(tok)
    parts, ok = [], True
    for i, group in enumerate(groups):
        if not group:
            at = bars[i - 1] if i else bars[0]
            diag.error("empty part", number, at.col, "remove the extra '|'")
            ok = False
            continue
        text = source[group[0].col - 1: group[-1].col - 1 + group[-1].width]
        try:
            parts.append(_parse_part(group, text, machine))
        except _PartError as e:
            diag.error(e.message, number, e.token.col, e.hint, e.token.width)
            ok = False
    if ok and _check_combination(parts, number, diag):
        return parts
    return []


def _check_combination(parts: list[_Part], number: int, diag: Diagnostics) -> bool:
    """One word is one type, with at most one part of each kind; nop stands alone."""
    first = parts[0]
    for part in parts[1:]:
        if (part.kind in _TYPE1) != (first.kind in _TYPE1):
            one, two = (first, part) if first.kind in _TYPE1 else (part, first)
            diag.error(f"type-1 part '{_shown(one.text)}' and type-2 part "
                       f"'{_shown(two.text)}' on one line",
                       number, part.first.col,
                       "a word either issues AU/MU operations (type 1) or moves data and "
                       "branches (type 2); put them on separate lines", len(part.text))
            return False
    seen: dict[str, _Part] = {}
    for part in parts:
        if part.kind == "nop" and len(parts) > 1:
            diag.error("nop cannot be combined with other parts", number, part.first.col,
                       "leave the nop out", 3)
            return False
        if part.kind in seen:
            what = {"add": "two adds", "mul": "two multiplies", "ib": "two IB reads",
                    "ob": "two OB writes", "seq": "two sequencing parts"}[part.kind]
            diag.error(f"{what} on one line", number, part.first.col,
                       _KIND_LIMIT_HINTS[part.kind], len(part.text))
            return False
        seen[part.kind] = part
    return True


def _parse_part(toks: list[_Token], text: str, machine: Machine) -> _Part:
    head = toks[0]
    word = head.text
    if word == "nop":
        _expect_end(toks, 1)
        return _Part("nop", head, text)
    if word in _SEQ_KEYWORDS:
        return _parse_seq(toks, text, machine)
    if word == "ob" and len(toks) > 1 and toks[1].text == "=":
        part = _Part("ob", head, text, register=_register(toks, 2, machine))
        _expect_end(toks, 3)
        return part
    if word == "ib" and len(toks) > 1 and toks[1].text == "=":
        raise _PartError("cannot write to IB", head,
                         "the IB is the input FIFO: read it with rX = ib")
    if len(toks) < 2 or toks[1].text != "=":
        if _REGISTER.fullmatch(word) or word.startswith("r") and word[1:].isdigit():
            raise _PartError(f"expected '=' after '{_shown(word)}'",
                             toks[1] if len(toks) > 1 else head, _FORMS_HINT)
        raise _PartError(f"cannot parse '{_shown(text)}'", head, _FORMS_HINT)
    dest = _register(toks, 0, machine)
    if len(toks) == 3 and toks[2].text == "ib":
        return _Part("ib", head, text, register=dest)
    if len(toks) == 3 and toks[2].text == "ob":
        raise _PartError("cannot read OB", toks[2],
                         "the OB is the output FIFO: write it with ob = rY")
    a = _register(toks, 2, machine)
    if len(toks) < 4:
        raise _PartError(f"expected '+' or '*' after '{_shown(toks[2].text)}'", toks[2],
                         _FORMS_HINT)
    op = toks[3]
    if op.text == "-":
        raise _PartError("there is no subtract", op,
                         "the AU only adds: negate an operand with a multiply by a register "
                         "holding -1")
    if op.text not in "+*":
        raise _PartError(f"expected '+' or '*', found '{_shown(op.text)}'", op, _FORMS_HINT)
    b = _register(toks, 4, machine)
    _expect_end(toks, 5)
    return _Part("add" if op.text == "+" else "mul", head, text, op=AluOp(a, b, dest))


def _parse_seq(toks: list[_Token], text: str, machine: Machine) -> _Part:
    head = toks[0]
    seq = _SEQ_KEYWORDS[head.text]
    part = _Part("seq", head, text, seq=seq)
    pos = 1
    if seq == Seq.LOAD_LC:
        if len(toks) < 2 or toks[1].text != "=":
            raise _PartError("expected '=' after 'lc'", toks[min(1, len(toks) - 1)],
                             "load the loop counter with lc = N")
        part.count = _count(toks, 2, machine)
        pos = 3
    elif seq in (Seq.JUMP, Seq.CALL, Seq.LOOP):
        part.target = _target(toks, 1, machine)
        pos = 2
    if pos < len(toks) and toks[pos].text == "if":
        if seq in (Seq.LOOP, Seq.LOAD_LC):
            raise _PartError(f"{head.text} takes no condition", toks[pos],
                             "only goto, call, ret and halt are conditional")
        part.cond, part.invert, pos = _condition(toks, pos)
    _expect_end(toks, pos)
    return part


def _condition(toks: list[_Token], pos: int) -> tuple[Cond, bool, int]:
    """Parse `if [!]COND` starting at toks[pos] (the `if`)."""
    pos += 1
    invert = pos < len(toks) and toks[pos].text == "!"
    pos += invert
    if pos >= len(toks):
        raise _PartError("expected a condition after 'if'", toks[pos - 1],
                         "conditions: " + " ".join(_CONDITIONS))
    name = toks[pos]
    if name.text not in _CONDITIONS:
        close = difflib.get_close_matches(name.text, list(_CONDITIONS), n=1)
        hint = f"did you mean '{close[0]}'? " if close else ""
        raise _PartError(f"unknown condition '{_shown(name.text)}'", name,
                         hint + "conditions: " + " ".join(_CONDITIONS))
    return _CONDITIONS[name.text], invert, pos + 1


def _register(toks: list[_Token], i: int, machine: Machine) -> int:
    if i >= len(toks):
        raise _PartError("expected a register", toks[-1], _FORMS_HINT)
    tok = toks[i]
    m = _REGISTER.fullmatch(tok.text)
    if m and _int(m.group(1)) < machine.registers:
        return int(m.group(1))
    if tok.text.startswith("r") and tok.text[1:].isdigit():
        raise _PartError(f"unknown register {_shown(tok.text)}", tok,
                         f"registers are r0..r{machine.registers - 1}")
    raise _PartError(f"expected a register, found '{_shown(tok.text)}'", tok,
                     f"registers are r0..r{machine.registers - 1}")


def _number(tok: _Token) -> int | None:
    if not _NUMBER.fullmatch(tok.text):
        return None
    return _int(tok.text)


def _int(text: str) -> int:
    """A decimal or 0x integer (matched by _NUMBER); one of more than _MAX_DIGITS digits is
    returned as 2**128, above every field's range, without converting it."""
    digits = text[2:] if text[:2].lower() == "0x" else text
    if len(digits.lstrip("0")) > _MAX_DIGITS:
        return 1 << 128
    return int(digits, 16) if digits is not text else int(text)


def _shown(text: str) -> str:
    """`text` for a message: a long one cut in the middle."""
    return text if len(text) <= 40 else f"{text[:16]}...{text[-8:]} ({len(text)} characters)"


def _count(toks: list[_Token], i: int, machine: Machine) -> int:
    if i >= len(toks):
        raise _PartError("expected a loop count after 'lc ='", toks[-1],
                         f"a count is 0..{machine.lc_max}")
    value = _number(toks[i])
    if value is None:
        raise _PartError(f"expected a loop count, found '{_shown(toks[i].text)}'", toks[i],
                         f"a count is a decimal or 0x hex number, 0..{machine.lc_max}")
    if value > machine.lc_max:
        raise _PartError(f"loop count {_shown(toks[i].text)} out of range", toks[i],
                         f"the LC holds 0..{machine.lc_max}")
    return value


def _target(toks: list[_Token], i: int, machine: Machine) -> _Target:
    if i >= len(toks):
        raise _PartError(f"expected a label or an address after '{_shown(toks[0].text)}'", toks[0])
    tok = toks[i]
    value = _number(tok)
    if value is not None:
        if value >= _address_limit(machine):
            raise _PartError(f"branch target {_shown(tok.text)} out of range", tok,
                             f"addresses are 0..{_address_limit(machine) - 1}")
        return _Target(None, value, tok)
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.]*", tok.text) or tok.text == "if":
        raise _PartError(f"expected a label or an address, found '{_shown(tok.text)}'", tok)
    return _Target(tok.text, 0, tok)


def _expect_end(toks: list[_Token], n: int) -> None:
    if len(toks) > n:
        raise _PartError(f"unexpected '{_shown(toks[n].text)}'", toks[n], _FORMS_HINT)


def _address_limit(machine: Machine) -> int:
    return min(machine.pm_words, 1 << machine.pc_bits)


def _encode_line(line: _Line, labels: dict, machine: Machine, diag: Diagnostics) -> int:
    """Pass 2: resolve the line's target and encode it (0 for a line that did not parse)."""
    if not line.parts:
        return 0
    kinds = {part.kind: part for part in line.parts}
    if line.parts[0].kind in _TYPE1:
        ins: Type1 | Type2 = Type1(au=kinds["add"].op if "add" in kinds else None,
                                   mu=kinds["mul"].op if "mul" in kinds else None)
    else:
        ib = kinds["ib"].register if "ib" in kinds else None
        ob = kinds["ob"].register if "ob" in kinds else None
        seq = kinds.get("seq")
        if seq is None:
            ins = Type2(ib=ib, ob=ob)
        else:
            target = _resolve(seq.target, labels, line, machine, diag)
            if target is None:
                return 0
            ins = Type2(ib=ib, ob=ob, seq=seq.seq, cond=seq.cond, invert=seq.invert,
                        target=target, count=seq.count)
    try:
        return encode(ins)
    except EncodingError as e:
        diag.error(e.message, line.number, line.parts[0].first.col)
        return 0


def _resolve(target: _Target | None, labels: dict, line: _Line, machine: Machine,
             diag: Diagnostics) -> int | None:
    """The address a target names, or None after recording why it has none."""
    if target is None:
        return 0
    if target.label is None:
        return target.address
    tok = target.token
    if target.label not in labels:
        close = difflib.get_close_matches(target.label, list(labels), n=1)
        diag.error(f"undefined label '{target.label}'", line.number, tok.col,
                   f"did you mean '{close[0]}'?" if close else "", tok.width)
        return None
    address = labels[target.label][0]
    if address >= _address_limit(machine):
        diag.error(f"label '{target.label}' is at address {address}, past the PM",
                   line.number, tok.col, f"addresses are 0..{_address_limit(machine) - 1}",
                   tok.width)
        return None
    return address
