"""`-D NAME=VALUE` overrides of `const` declarations (language.md, "Constants").

A define names a scalar const (`Kp`) or one scalar element of a const family (`m[2]`)
and replaces its declared value before anything reads it, so consts computed from it
(`const Kv = 2*sqrt(Kp)`) follow.  `Defines` hands each declaration its overrides and
remembers which were used; the semantic pass reports the rest.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field

from apacc.frontend import pretty

KEY = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[\s*([+-]?\d+)\s*\])?\s*\Z")


@dataclass(frozen=True)
class Define:
    key: str  # as given, e.g. "m[2]"
    name: str
    index: int | None
    value: float

    def __str__(self) -> str:
        return f"-D {self.key}={pretty.number(self.value)}"


@dataclass
class Defines:
    """The parsed defines; `malformed` holds the messages of keys that name nothing."""

    by_name: dict[str, list[Define]] = field(default_factory=dict)
    malformed: list[str] = field(default_factory=list)
    used: set[str] = field(default_factory=set)

    @classmethod
    def parse(cls, defines: Mapping[str, float] | None) -> Defines:
        out = cls()
        for key, value in (defines or {}).items():
            m = KEY.match(key)
            if m is None:
                out.malformed.append(f"-D {key}: expected NAME or NAME[index]")
                continue
            try:
                number = float(value)
            except (TypeError, ValueError):
                out.malformed.append(f"-D {key}: the value {value!r} is not a number")
                continue
            if not math.isfinite(number):
                out.malformed.append(f"-D {key}: the value must be finite")
                continue
            index = None if m.group(2) is None else int(m.group(2))
            out.by_name.setdefault(m.group(1), []).append(Define(key, m.group(1), index, number))
        return out

    def take(self, name: str) -> list[Define]:
        """The defines of `name`, marked used."""
        found = self.by_name.get(name, [])
        self.used.update(d.key for d in found)
        return found

    def unused(self) -> list[Define]:
        return [d for ds in self.by_name.values() for d in ds if d.key not in self.used]
