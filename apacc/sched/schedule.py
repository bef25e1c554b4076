"""A schedule is plain data: when each IR node issues in the loop body (docs/scheduling.md).

Schedulers are functions `(graph, machine, budget) -> Schedule`; `apacc.sched.verify`
checks any Schedule independently of who made it; `apacc.backend.emit` turns a verified
Schedule into program words.  Nothing here knows how a schedule was found.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

SCHEDULERS = ("list", "cpsat")
DEFAULT_SCHEDULER = "list"


@dataclass(frozen=True)
class Bounds:
    """Lower bounds on the loop-body length (docs/scheduling.md, "Lower bounds").

    resource      -- type-2 words (one per IB read and per OB write, less the pairs that
                     can share a word, at least one for the branch) plus the larger of the
                     AU and MU op counts
    critical_path -- longest latency-weighted path from an IB read to an OB write, plus
                     the branch word
    head_tail     -- over every head a and tail b: a + b + the words needed by the nodes
                     that cannot issue before cycle a and need more than b cycles after
                     their issue (0 when not computed)
    """

    resource: int
    critical_path: int
    head_tail: int = 0

    @property
    def value(self) -> int:
        return max(self.resource, self.critical_path, self.head_tail)


@dataclass(frozen=True)
class Schedule:
    """One program's loop body, run once per set point.

    length    -- body cycles; cycle `length - 1` is a type-2 word that also branches back
                 to cycle 0
    cycle     -- IR node -> body cycle it issues in: add on the AU, mul on the MU, input
                 its IB read, output its OB write.  Constants are not in it: the prologue
                 reads each into its register once, from the init stream.
    register  -- IR node -> RF register, for every const, input, add and mul; empty until
                 `apacc.sched.regalloc` has run
    constants -- const nodes in prologue (init stream) order
    bounds    -- the lower bounds the schedule was measured against
    scheduler -- "list" or "cpsat"
    status    -- "optimal" (length equals a proven bound), "feasible" (solver improved or
                 matched the list schedule without proof), or "list" (list schedule kept)
    best_bound -- the best proven lower bound on the length (>= bounds.value)
    cut_by_clock -- a CP-SAT search was stopped by the wall-clock limit before its
                 deterministic limit, so this result may not reproduce

    A body cycle holding an add or a mul is a type-1 word; every other cycle (IB reads,
    OB writes, the branch, or nothing) is a type-2 word.
    """

    length: int
    cycle: Mapping[int, int]
    constants: tuple[int, ...]
    bounds: Bounds
    scheduler: str
    status: str
    best_bound: int
    register: Mapping[int, int] = field(default_factory=dict)
    cut_by_clock: bool = False

    @property
    def gap(self) -> float:
        """Relative distance from the best proven bound: (length - best_bound) / length."""
        return (self.length - self.best_bound) / self.length if self.length else 0.0
