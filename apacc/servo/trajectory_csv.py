"""Trajectory files: set points as CSV, read with `file:line:col: error:` diagnostics
(docs/servo.md, "Trajectory files").

    # optional comment lines
    time,q[1],q[2],q[3],q[4],q[5],q[6][,qd[1],...,qd[6]]
    0.000,0.0,0.785398,-3.141593,0.0,0.785398,0.0
    0.028,...

`time` in seconds, evenly spaced (the spacing is the set-point period and must be a whole
number of servo ticks); `q[i]` in rad within the on-chip sin/cos range |q| <= 2 pi
(apacc/servo/sincos.py); `qd[i]` in rad/s, optional as a complete group.  Without them the
set-point velocities are central differences of the positions (one-sided at the two ends),
so the cubic segments form a Catmull-Rom spline.  Columns may come in any order.  Every
problem of the file is reported at once, before anything runs, as one `SourceError`.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from apacc.diagnostics import Diagnostics
from apacc.errors import ApaccError
from apacc.fileio import read_text
from apacc.servo.sincos import Q_RANGE
from apacc.servo.trajectory import TICK, Trajectory, ticks_per_period

JOINTS = 6
_SPACING_TOLERANCE = 1e-6


@dataclass(frozen=True)
class _Field:
    text: str
    line: int
    col: int


def read_trajectory(
    path: str | os.PathLike, tick: float = TICK, joints: int = JOINTS
) -> Trajectory:
    """The `Trajectory` of a CSV file (format above); a bad file raises `SourceError`."""
    return parse_trajectory(read_text(path), str(path), tick=tick, joints=joints)


def parse_trajectory(
    text: str, filename: str = "<trajectory>", tick: float = TICK, joints: int = JOINTS
) -> Trajectory:
    """`read_trajectory` on the text of a file."""
    diags = Diagnostics(filename, text)
    rows = _split(text)
    if not rows:
        diags.error("no header line", hint=f"expected: {', '.join(_names(joints, True))}")
        diags.raise_if_errors()
    header, data = rows[0], rows[1:]
    columns = _columns(header, joints, diags)
    values = np.full((len(data), len(header)), np.nan)
    for r, row in enumerate(data):
        if len(row) != len(header):
            _error_at(diags, row[min(len(row), len(header)) - 1],
                      f"{len(row)} fields, the header has {len(header)}")
            continue
        for c, cell in enumerate(row):
            values[r, c] = _number(cell, diags)
    if len(data) < 2:
        diags.error(f"{len(data)} set point(s); need at least two", header[0].line, 1)
    diags.raise_if_errors()
    time = values[:, columns["time"]]
    period = _check_times(time, [row[columns["time"]] for row in data], tick, diags)
    q = values[:, [columns[f"q[{i}]"] for i in range(1, joints + 1)]]
    _check_range(q, data, [columns[f"q[{i}]"] for i in range(1, joints + 1)], diags)
    diags.raise_if_errors()
    if "qd[1]" in columns:
        qd = values[:, [columns[f"qd[{i}]"] for i in range(1, joints + 1)]]
    else:
        qd = np.gradient(q, period, axis=0, edge_order=1)
    return Trajectory(
        q=q,
        qd=qd,
        setpoint_period=period,
        tick=tick,
        start_time=float(time[0]),
        name=Path(filename).name,
    )


def format_trajectory(trajectory: Trajectory) -> str:
    """CSV text of `trajectory` with velocity columns; reads back to the same set points."""
    j = trajectory.joints
    lines = [",".join(_names(j, True))]
    times = trajectory.setpoint_times()
    for k in range(trajectory.segments + 1):
        fields = [times[k], *trajectory.q[k], *trajectory.qd[k]]
        lines.append(",".join(repr(float(x)) for x in fields))
    return "\n".join(lines) + "\n"


def _names(joints: int, with_velocity: bool) -> list[str]:
    names = ["time"] + [f"q[{i}]" for i in range(1, joints + 1)]
    if with_velocity:
        names += [f"qd[{i}]" for i in range(1, joints + 1)]
    return names


def _split(text: str) -> list[list[_Field]]:
    """Non-blank, non-comment lines as fields with their 1-based line and column."""
    rows = []
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        fields, col = [], 1
        for piece in line.split(","):
            stripped = piece.strip()
            lead = len(piece) - len(piece.lstrip())
            fields.append(_Field(stripped, number, col + lead))
            col += len(piece) + 1
        rows.append(fields)
    return rows


def _columns(header: list[_Field], joints: int, diags: Diagnostics) -> dict[str, int]:
    """Column index of each known name; unknown, repeated and missing names diagnosed."""
    known = set(_names(joints, True))
    columns: dict[str, int] = {}
    for index, cell in enumerate(header):
        if cell.text not in known:
            _error_at(diags, cell, f"unknown column {cell.text!r}",
                      hint=f"columns are time, q[1]..q[{joints}] and optionally "
                           f"qd[1]..qd[{joints}]")
        elif cell.text in columns:
            _error_at(diags, cell, f"column {cell.text!r} appears twice")
        else:
            columns[cell.text] = index
    line = header[0].line
    missing = [name for name in _names(joints, False) if name not in columns]
    if missing:
        diags.error(
            f"missing column{'s' if len(missing) > 1 else ''}: {', '.join(missing)}", line, 1
        )
    velocities = [f"qd[{i}]" for i in range(1, joints + 1)]
    present = [name for name in velocities if name in columns]
    if present and len(present) != joints:
        absent = [name for name in velocities if name not in columns]
        diags.error(
            f"velocity columns incomplete: no {', '.join(absent)}",
            line,
            1,
            hint="give all of qd[1]..qd[n] or none (then they come from differences)",
        )
    return columns


def _number(cell: _Field, diags: Diagnostics) -> float:
    try:
        value = float(cell.text)
    except ValueError:
        _error_at(diags, cell, f"not a number: {cell.text!r}")
        return math.nan
    if not math.isfinite(value):
        _error_at(diags, cell, f"not a finite number: {cell.text!r}")
    return value


def _check_times(time: np.ndarray, cells: list[_Field], tick: float, diags: Diagnostics) -> float:
    """The set-point period: the first spacing, which every spacing must repeat."""
    period = float(time[1] - time[0])
    if period <= 0:
        _error_at(diags, cells[1], f"time {cells[1].text} does not increase")
        return period
    try:
        ticks_per_period(period, tick)
    except ApaccError:
        _error_at(diags, cells[1], f"set-point period {period:.6g} s is not a whole number "
                                   f"of {tick:g} s ticks")
    for k in range(2, len(time)):
        expected = time[0] + k * period
        if abs(time[k] - expected) > _SPACING_TOLERANCE:
            _error_at(diags, cells[k], f"time {cells[k].text} breaks the set-point spacing: "
                                       f"expected {expected:.6g}",
                      hint=f"set points must be evenly spaced, {period:.6g} s apart")
    return period


def _check_range(
    q: np.ndarray, data: list[list[_Field]], q_columns: list[int], diags: Diagnostics
) -> None:
    for r, c in zip(*np.nonzero(np.abs(q) > Q_RANGE), strict=True):
        cell = data[r][q_columns[c]]
        _error_at(diags, cell, f"q[{c + 1}] = {cell.text} rad is outside the on-chip sin/cos "
                               f"range [-{Q_RANGE:.6g}, {Q_RANGE:.6g}]")


def _error_at(diags: Diagnostics, cell: _Field, message: str, hint: str = "") -> None:
    """An error under the text of `cell` (one caret for an empty cell)."""
    diags.error(message, cell.line, cell.col, hint=hint, width=max(1, len(cell.text)))
