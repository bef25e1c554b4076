"""A whole sweep: its tasks, resuming from a results file, the rows, and the text table a
person reads (docs/explore.md).

`run_sweep` makes one `Task` per source and variant, leaves out those whose rows a results
file already holds (`resume`), runs the rest on an executor (`apacc.explore.engine`),
journals each row as it arrives, and returns every row sorted by its key.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from apacc.explore.engine import run_tasks
from apacc.explore.sweep import Parameter, variants
from apacc.explore.table import (
    Journal,
    ResultsError,
    read_results,
    row_key,
    sort_rows,
    table_csv,
)
from apacc.explore.variant import MISMATCH, REJECTED, Task
from apacc.fileio import write_atomic
from apacc.machine import APAC, Machine
from apacc.machine_file import FIELDS, differences


@dataclass(frozen=True)
class Sweep:
    """What to run: sources (name, text), base machines, swept parameters, and the options
    every variant shares."""

    sources: tuple[tuple[str, str], ...]
    parameters: tuple[Parameter, ...] = ()
    bases: tuple[Machine, ...] = (APAC,)
    scheduler: str = "list"
    time_limit: float = 60.0
    setpoints: int = 8
    samples: int = 64

    def machines(self) -> list[Machine]:
        return variants(list(self.bases), list(self.parameters))

    def tasks(self) -> list[Task]:
        """One task per source and variant, in row-key order."""
        out = []
        for name, text in sorted(self.sources):
            digest = hashlib.sha256(text.encode()).hexdigest()
            out += [Task(name, text, digest, m, self.scheduler, self.time_limit,
                         self.setpoints, self.samples) for m in self.machines()]
        return sorted(out, key=Task.key)

    def describe(self) -> dict:
        """The sweep as JSON values (the `sweep` entry of the JSON table)."""
        return {"sources": sorted(name for name, _ in self.sources),
                "parameters": {p.name: list(p.values) for p in self.parameters},
                "bases": [differences(m) for m in self.bases],
                "scheduler": self.scheduler, "time_limit": self.time_limit,
                "setpoints": self.setpoints, "samples": self.samples,
                "variants": len(self.machines())}


def run_sweep(sweep: Sweep, pool, results: str | os.PathLike | None = None,
              resume: bool = False,
              progress: Callable[[dict, int, int], None] | None = None) -> list[dict]:
    """Every row of `sweep`, sorted; with `results`, the CSV journal there, rewritten sorted
    at the end.  `resume` keeps the rows the file already holds (each must be a variant of
    this sweep: `ResultsError` otherwise) and runs only the others.  `progress(row, done,
    total)` is called for each new row."""
    tasks = sweep.tasks()
    wanted = {t.key() for t in tasks}
    done = []
    if resume and results is not None and Path(results).exists():
        done = read_results(results)
        for number, row in enumerate(done, 2):
            if row_key(row) not in wanted:
                raise ResultsError(
                    f"{results}:{number}: error: the row for {row['source']} on "
                    f"{_machine_text(row)} is not a variant of this sweep (another sweep, "
                    "source or scheduler); give another -o or drop --resume")
    have = {row_key(r) for r in done}
    todo = [t for t in tasks if t.key() not in have]
    rows = list(done)
    journal = Journal(results, done) if results is not None else None

    def add(row: dict) -> None:
        rows.append(row)
        if journal:
            journal.add(row)
        if progress:
            progress(row, len(rows), len(tasks))

    try:
        run_tasks(todo, pool, add)
    finally:
        if journal:
            journal.close()
    rows = sort_rows(rows)
    if results is not None:
        write_atomic(results, table_csv(rows))
    return rows


def _machine_text(row: dict) -> str:
    diff = [f"{f}={row[f]}" for f in FIELDS if row[f] != getattr(APAC, f)]
    return ", ".join(diff) or "the APAC"


def mismatches(rows: list[dict]) -> list[dict]:
    return [r for r in rows if r["status"] == MISMATCH]


def rejected_sources(rows: list[dict]) -> list[dict]:
    """For each source that no variant compiled (a source error), its first row."""
    by_source: dict[str, list[dict]] = {}
    for r in rows:
        by_source.setdefault(r["source"], []).append(r)
    return [mine[0] for mine in by_source.values()
            if all(r["status"] == REJECTED for r in mine)]


def format_table(rows: list[dict], parameters: list[str]) -> str:
    """The rows as a text table: source, the swept parameters, the main figures."""
    head = ["source", *parameters, "status", "cycles", "bound", "regs", "words", "us",
            "AU", "MU", "sim"]
    body = []
    for r in rows:
        body.append([Path(r["source"]).name, *(_num(r[p]) for p in parameters), r["status"],
                     _num(r["cycles"]), _num(r["lower_bound"]), _num(r["registers_used"]),
                     _num(r["program_words"]), _num(r["us_per_setpoint"], ".1f"),
                     _pct(r["au_utilization"]), _pct(r["mu_utilization"]),
                     _num(r["sim_cycles"], "g")])
    width = [max(len(str(x)) for x in col) for col in zip(head, *body, strict=True)]
    lines = ["  ".join(str(x).rjust(w) for x, w in zip(line, width, strict=True)).rstrip()
             for line in (head, *body)]
    return "\n".join(lines) + "\n"


def _num(x, spec: str = "") -> str:
    return "-" if x is None else format(x, spec)


def _pct(x) -> str:
    return "-" if x is None else f"{100 * x:.1f}%"
