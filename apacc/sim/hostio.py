"""What the host sends and what it writes out (docs/simulator.md, "Host model", "Files").

- The host stream: the image's init words, then the set-point input words: rows of
  `inputs` in I/O-map order, or `ib_words` as given, or, with neither and an image that has
  an I/O map, seeded random inputs (uniform in [-1, 1)) for a number of set points.
- `--inputs FILE.csv`: a header row naming every input of the I/O map once (any order),
  then one row per set point; every value a finite number.  Columns of other declared inputs
  are ignored (apacc/iocolumns.py decides which columns are used).
- `--ib-words FILE`: one number a line: a decimal value (sent rounded to float32) or a `0x`
  raw 32-bit word; a line of the `--ob-words` form (value, then hex word) sends the word.
- `--outputs FILE.csv`: header of output names, one row per set point, each value printed
  so that it parses back to the identical float32.
- `--ob-words FILE`: one OB word a line, the value to 9 significant digits, then the word.

Text-file errors are `file:line:col: error:` diagnostics, the first 20 of a file at once
(then reading stops: a file of 100,000 bad rows costs no more than one of 21).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence

import numpy as np

from apacc import arith
from apacc.backend.image import Image, with_streamed
from apacc.diagnostics import Diagnostics
from apacc.errors import ApaccError
from apacc.fileio import read_lines
from apacc.iocolumns import ignored_note, select_columns

DEFAULT_SETPOINTS = 100
_HEX = re.compile(r"0[xX][0-9a-fA-F]+\Z")


def default_inputs(image: Image, setpoints: int = DEFAULT_SETPOINTS, seed: int = 0) -> np.ndarray:
    """Reproducible inputs: (setpoints x len(image.inputs)) float32, uniform in [-1, 1)."""
    if setpoints < 0:
        raise ApaccError(f"the number of set points must be >= 0, not {setpoints}")
    rng = np.random.default_rng(seed)
    return rng.uniform(-1.0, 1.0, (setpoints, len(image.inputs))).astype(np.float32)


def input_words(image: Image, inputs) -> list[int]:
    """The set-point words of an inputs array (rows of I/O-map order), rounded to float32,
    with the streamed constants in their places (`apacc.backend.image.with_streamed`)."""
    a = np.asarray(inputs, dtype=np.float64)
    if a.ndim == 1 and len(image.inputs) == 1:
        a = a[:, None]
    if a.ndim != 2 or a.shape[1] != len(image.inputs):
        raise ApaccError(f"inputs must have one column per input of the I/O map "
                         f"({len(image.inputs)}), not shape {a.shape}")
    bad = ~np.isfinite(a)
    if bad.any():
        row, col = (int(i) for i in np.argwhere(bad)[0])
        raise ApaccError(f"input {image.inputs[col]!r} of set point {row} is not finite")
    with np.errstate(over="ignore"):
        words = arith.words(a.ravel()) if a.size else np.zeros(0, np.uint32)
    wide = ~np.isfinite(arith.values(words))
    if wide.any():
        i = int(np.argmax(wide))
        raise ApaccError(f"input {image.inputs[i % a.shape[1]]!r} of set point "
                         f"{i // a.shape[1]} does not fit in float32")
    if a.size:
        words = with_streamed(image, words.reshape(a.shape)).ravel()
    return [int(w) for w in words]


def ib_word_list(ib_words: Sequence) -> list[int]:
    """Raw words as given: ints are 32-bit words, floats values sent as float32."""
    array = np.asarray(ib_words)
    if array.size == 0:
        return []
    if array.dtype.kind in "uib" or (array.dtype == object and all(
            isinstance(v, int | np.integer) for v in array.ravel())):
        ints = array.astype(object).ravel()
        bad = [w for w in ints if not 0 <= w < 1 << 32]
        if bad:
            raise ApaccError(f"IB word {bad[0]} is not a 32-bit word")
        return [int(w) for w in ints]
    values = array.astype(np.float64).ravel()
    with np.errstate(over="ignore", invalid="ignore"):
        nonfinite = ~np.isfinite(values.astype(np.float32))
    if nonfinite.any():
        raise ApaccError(f"IB value {values[np.argmax(nonfinite)]} is not a finite float32")
    return arith.words(values).tolist()


def host_stream(image: Image, inputs=None, ib_words=None, setpoints: int = DEFAULT_SETPOINTS,
                seed: int = 0) -> list[int]:
    """The whole stream the host feeds: init words, then the set-point words."""
    if inputs is not None and ib_words is not None:
        raise ApaccError("give set-point inputs or raw IB words, not both")
    if ib_words is not None:
        return list(image.init) + ib_word_list(ib_words)
    if inputs is None and image.inputs:
        inputs = default_inputs(image, setpoints, seed)
    if inputs is None:
        return list(image.init)
    if not image.inputs:
        raise ApaccError("the program has no I/O map; give raw IB words instead of inputs")
    return list(image.init) + input_words(image, inputs)


def read_inputs_csv(path: str, names: Sequence[str], declared: Sequence[str] = (),
                    note=None) -> np.ndarray:
    """Set-point rows of a CSV file, columns reordered to `names` (I/O-map order); read a
    row at a time, stopping after the first errors (`Diagnostics.full`).  Columns of
    `declared` inputs the program does not read are ignored; `note(text)`, if given, is
    told which (apacc/iocolumns.py)."""
    diag = Diagnostics(path)
    lines = read_lines(path)
    first = next(lines, None)
    if first is None or not first[1].strip():
        diag.error("no header row: the first line must name the inputs", 1, 1,
                   "expected: " + ",".join(names), source_line=first[1] if first else "")
        diag.raise_if_errors()
    assert first is not None  # raise_if_errors raised the error above
    header_line = first[1]
    header = _fields(header_line)
    columns = select_columns([name for _, name in header], names, declared)
    for problem in columns.problems:
        col, name = header[problem.column] if problem.column is not None else (1, "")
        diag.error(problem.message, 1, col, problem.hint, max(1, len(name)),
                   source_line=header_line)
    order = list(columns.order)
    rows = []
    for number, line in lines:
        if diag.full:
            diag.stop(number)
            break
        if not line.strip():
            continue
        fields = _fields(line)
        if len(fields) != len(header):
            diag.error(f"row has {len(fields)} values; the header names {len(header)}",
                       number, 1, source_line=line)
            continue
        row = []
        for col, text_value in fields:
            value = _finite(text_value)
            if value is None:
                diag.error(f"{_cut(text_value)!r} is not a finite float32 number", number, col,
                           width=max(1, len(text_value)), source_line=line)
            row.append(value)
        if not diag.errors:
            rows.append(row)
    if not rows and not diag.errors:
        diag.error("no set-point rows after the header", 1, 1, source_line=header_line)
    diag.raise_if_errors()
    if columns.ignored and note is not None:
        note(ignored_note(path, columns.ignored))
    table = np.array(rows, dtype=np.float64).reshape(len(rows), len(header))
    return table[:, order]


def read_ib_words(path: str) -> list[int]:
    """Raw IB words from a file of one number a line (`#` or `;` starts a comment), read a
    line at a time, stopping after the first errors."""
    diag = Diagnostics(path)
    words = []
    for number, raw in read_lines(path):
        if diag.full:
            diag.stop(number)
            break
        line = re.split(r"[#;]", raw, maxsplit=1)[0]
        tokens = [(m.start() + 1, m.group()) for m in re.finditer(r"\S+", line)]
        if not tokens:
            continue
        if len(tokens) > 2 or (len(tokens) == 2 and not _HEX.match(tokens[1][1])):
            diag.error("expected one number, or a value and its hex word", number,
                       tokens[-1][0], width=len(tokens[-1][1]), source_line=raw)
            continue
        col, tok = tokens[-1]
        if _HEX.match(tok):
            w = int(tok, 16) if len(tok) <= 12 else 1 << 32
            if w >= 1 << 32:
                diag.error(f"{_cut(tok)} is not a 32-bit word", number, col, width=len(tok),
                           source_line=raw)
            words.append(w)
            continue
        value = _finite(tok)
        if value is None:
            diag.error(f"{_cut(tok)!r} is not a finite float32 value", number, col,
                       width=len(tok), source_line=raw)
            continue
        words.append(int(arith.words(value)[0]))
    diag.raise_if_errors()
    return words


def _cut(text: str) -> str:
    """`text` for a message: a long one cut in the middle."""
    return text if len(text) <= 40 else f"{text[:16]}...{text[-8:]}"


def format_outputs_csv(names: Sequence[str], outputs: np.ndarray) -> str:
    """Named columns, one row per set point; each value the shortest text that parses back
    to the same float32."""
    lines = [",".join(names)]
    for row in np.asarray(outputs, dtype=np.float32):
        lines.append(",".join(str(v) for v in row))
    return "\n".join(lines) + "\n"


def format_ob_words(words: Sequence[int]) -> str:
    """One OB word a line: its value (9 significant digits), then the word in hex."""
    values: np.ndarray | list[float] = (arith.values(np.asarray(words, dtype=np.uint32))
                                        if len(words) else [])
    return "".join(f"{v:.9g} 0x{w:08x}\n" for v, w in zip(values, words, strict=True))


def _fields(line: str) -> list[tuple[int, str]]:
    """(1-based column, stripped text) of each comma-separated field."""
    out, start = [], 0
    for part in line.split(","):
        lead = len(part) - len(part.lstrip())
        out.append((start + lead + 1, part.strip()))
        start += len(part) + 1
    return out


def _finite(text: str) -> float | None:
    """The number `text` holds if it is finite once rounded to float32, else None."""
    try:
        value = float(text)
    except ValueError:
        return None
    return value if _fits_float32(value) else None


def _fits_float32(value: float) -> bool:
    with np.errstate(over="ignore"):
        return math.isfinite(value) and bool(np.isfinite(np.float32(value)))
