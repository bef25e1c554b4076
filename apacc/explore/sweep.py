"""Sweep specifications and the variants they stand for (docs/explore.md, "Sweeps").

A sweep is a list of base machines (the APAC, or machine files) and a list of parameters,
each with its values: `PARAM=V1,V2,...` or the whole-number range `PARAM=LO..HI` (both ends
included), or `PARAM=LO..HI:STEP`.  PARAM is any field of `apacc.machine.Machine`, checked
against `dataclasses.fields(Machine)` through `apacc.machine_file`, so a field added to
Machine is sweepable without a change here.  The variants are every base with every
combination of the values set (the cartesian product); two that describe the same machine
are one variant.  Variants are ordered by their machine's fields, in field order, so the
order does not depend on how the sweep was written.
"""

from __future__ import annotations

import dataclasses
import itertools
import re
from dataclasses import dataclass

from apacc.errors import EXIT_USAGE, ApaccError
from apacc.machine import Machine
from apacc.machine_file import FIELDS, parameter_value, unknown_parameter

_RANGE = re.compile(r"^\s*(-?\d+)\s*\.\.\s*(-?\d+)\s*(?::\s*(\d+)\s*)?$")
MAX_VALUES = 10_000
"""Most values one parameter may list, and most variants one sweep may hold."""


class SweepError(ApaccError):
    """A sweep that names no machine parameter, or a value the parameter cannot take: a
    usage error."""

    exit_code = EXIT_USAGE


@dataclass(frozen=True)
class Parameter:
    """One swept parameter and its values, in the order given."""

    name: str
    values: tuple


def parse_parameter(text: str) -> Parameter:
    """`PARAM=VALUES` (module docstring) as a Parameter; `SweepError` naming the problem."""
    name, sep, spec = text.partition("=")
    name = name.strip()
    if not sep or not name or not spec.strip():
        raise SweepError(f"error: --sweep {text!r}: expected PARAM=VALUES, e.g. "
                         "au_stages=1..5 or registers=128,192,256")
    if name not in FIELDS:
        raise SweepError(f"error: --sweep {text!r}: {unknown_parameter(name)}")
    kind = type(getattr(Machine(), name))
    raw = _range(text, spec) if _RANGE.match(spec) else [_number(text, v, kind)
                                                        for v in spec.split(",")]
    values = []
    for v in raw:
        try:
            value = parameter_value(name, v)
        except ValueError as e:
            raise SweepError(f"error: --sweep {text!r}: {e}") from None
        if value not in values:
            values.append(value)
    return Parameter(name, tuple(values))


def _range(text: str, spec: str) -> list[int]:
    m = _RANGE.match(spec)
    assert m is not None  # the caller matched it
    lo, hi, step = m.groups()
    lo, hi, step = int(lo), int(hi), int(step or 1)
    if hi < lo or step < 1:
        raise SweepError(f"error: --sweep {text!r}: the range {lo}..{hi} holds no value "
                         f"(LO <= HI and a STEP >= 1)")
    if (hi - lo) // step + 1 > MAX_VALUES:
        raise SweepError(f"error: --sweep {text!r}: more than {MAX_VALUES} values")
    return list(range(lo, hi + 1, step))


def _number(text: str, value: str, kind: type):
    value = value.strip()
    try:
        return int(value, 0) if kind is int else float(value)
    except ValueError:
        what = "a whole number" if kind is int else "a number"
        raise SweepError(f"error: --sweep {text!r}: expected {what}, got {value!r}") from None


def variants(bases: list[Machine], parameters: list[Parameter]) -> list[Machine]:
    """Every base with every combination of the parameters' values, without repeats, in
    the order of their fields' values (module docstring)."""
    names = [p.name for p in parameters]
    if len(set(names)) < len(names):
        twice = sorted({n for n in names if names.count(n) > 1})
        raise SweepError(f"error: --sweep names {', '.join(twice)} more than once")
    count = len(bases)
    for p in parameters:
        count *= len(p.values)
    if count > MAX_VALUES:
        raise SweepError(f"error: the sweep holds {count} variants; at most {MAX_VALUES}")
    out = {}
    for base in bases:
        for combo in itertools.product(*(p.values for p in parameters)):
            m = dataclasses.replace(base, **dict(zip(names, combo, strict=True)))
            out[machine_key(m)] = m
    return [out[k] for k in sorted(out)]


def machine_key(machine: Machine) -> tuple:
    """The machine's field values in field order: how variants are told apart and sorted."""
    return tuple(getattr(machine, f) for f in FIELDS)
