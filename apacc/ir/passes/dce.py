"""Dead-code elimination (docs/ir.md, "dce")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import networkx as nx

from apacc.ir.passes.rewrite import remove_dead


@dataclass(frozen=True)
class DeadCodeElimination:
    """A node no output depends on is removed.  Inputs stay even when unread: they are
    the words the host sends each set point, and the I/O map must not change."""

    name: ClassVar[str] = "dce"

    def apply(self, g: nx.DiGraph, machine) -> nx.DiGraph:
        remove_dead(g)
        return g
