"""The compiler pipeline, one way for every program: source -> block program -> passes ->
schedule -> words (docs/compiler.md).

    lower_source (apacc/frontend)    text -> `BlockProgram` (a plain program: one block)
    optimise     (apacc/ir/blocks)   the pass pipeline on every block
    schedule     (apacc/sched)       loop-body schedules, pinned constants and states,
                                     registers, checked by `check_schedule`
    emit_program (apacc/backend)     words, init stream, I/O map, listing annotations

`compile_text` is what `apacc compile`, `apacc verify` and `apacc.compile` all call; each
stage is a function of the previous stage's result and the `Machine`, so every stage can
be run and tested on its own.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TextIO

import networkx as nx

from apacc import __version__
from apacc.backend.emit import Layout, emit_program
from apacc.backend.image import Image
from apacc.diagnostics import Diagnostics
from apacc.frontend.lower import lower_source
from apacc.ir.blocks import BlockProgram, optimise
from apacc.ir.graph import op_counts
from apacc.ir.passes import DEFAULT_PIPELINE
from apacc.machine import APAC, Machine
from apacc.machine_file import machine_record
from apacc.robots.embed import embedded as embedded_robot
from apacc.sched.admission import admit, admit_outputs
from apacc.sched.program import ProgramSchedule, schedule
from apacc.sched.schedule import DEFAULT_SCHEDULER, SCHEDULERS, Schedule


@dataclass(frozen=True)
class Options:
    """Everything that decides the output bytes; the same Options give the same `.bin`.

    scheduler  -- "list" (default: fast) or "cpsat" (OR-Tools, bounded by `time_limit`)
    registers  -- register budget (default: all of the machine's registers)
    time_limit -- CP-SAT wall-clock limit in seconds
    fold       -- False keeps every robot parameter an opaque constant register
    defines    -- `-D NAME=VALUE` overrides of `const` declarations
    pipeline   -- pass specs, in order: a name, or `name{option=value,...}`
                  (default: apacc.ir.passes.DEFAULT_PIPELINE)
    machine    -- the target machine
    """

    scheduler: str = DEFAULT_SCHEDULER
    registers: int | None = None
    time_limit: float = 60.0
    fold: bool = True
    defines: tuple[tuple[str, float], ...] = ()
    pipeline: tuple[str, ...] = DEFAULT_PIPELINE
    machine: Machine = APAC

    def __post_init__(self):
        if self.scheduler not in SCHEDULERS:
            raise ValueError(f"unknown scheduler {self.scheduler!r}")


@dataclass
class Compiled:
    """Every stage's result of one compilation.

    lowered_program / optimised -- the block program before and after the passes (on-chip
                 cuts still in place)
    program    -- its schedule: pool, every block's scheduling graph and schedule
    pass_stats -- block name -> the pipeline's op-count rows
    layout     -- where the blocks sit in the program memory
    The single-graph views `lowered`, `graph`, `schedule` and `main_pass_stats` describe
    the *main* block: the tick block when there is one, else the set-point block (for a
    plain program, the program).  The stats count one whole set point."""

    filename: str
    source_hash: str
    lowered_program: BlockProgram
    optimised: BlockProgram
    pass_stats: dict[str, list]
    program: ProgramSchedule
    layout: Layout
    image: Image
    annotations: list[str]
    diagnostics: Diagnostics
    options: Options
    stats: dict = field(default_factory=dict)

    @property
    def main(self) -> int:
        """Index of the main block."""
        return len(self.program.blocks) - 1

    @property
    def lowered(self) -> nx.DiGraph:
        """The main block's graph as lowered."""
        return self.lowered_program.blocks[self.main].graph

    @property
    def graph(self) -> nx.DiGraph:
        """The main block's scheduling graph (sin/cos spliced, constants pooled by word,
        state reads as pinned consts, copies included)."""
        return self.program.blocks[self.main].graph

    @property
    def schedule(self) -> Schedule:
        """The schedule of exactly `graph`."""
        return self.program.blocks[self.main].schedule

    @property
    def main_pass_stats(self) -> list:
        return self.pass_stats[self.program.blocks[self.main].name]


def compile_text(text: str, filename: str = "<source>", options: Options = Options(),
                 log: TextIO | None = None) -> Compiled:
    """Compile one source file to a verified, loadable program image."""
    machine = options.machine
    lowered = lower_source(text, filename, defines=dict(options.defines), fold=options.fold,
                           machine=machine)
    for block in lowered.program.blocks:
        admit_outputs(block.graph, machine, filename)
    optimised, pass_stats = optimise(lowered.program, machine, options.pipeline)
    admit([b.graph for b in optimised.blocks], machine, filename)
    sched = schedule(optimised, machine, scheduler=options.scheduler,
                     registers=options.registers, time_limit=options.time_limit, log=log)
    stats = program_stats(sched, options)
    metadata = program_metadata(filename, lowered.source_hash, options, stats)
    declared = lowered.program.setpoint.inputs()
    if len(declared) > len(optimised.setpoint.inputs()):  # docs/container.md, "declared_inputs"
        metadata["declared_inputs"] = declared
    robot = embedded_robot(text, filename)
    if robot is not None:  # a program apacc gen wrote: its description (docs/robots.md)
        metadata["robot"] = robot
    image, annotations, layout = emit_program(sched, machine, metadata)
    stats["pm_words"] = len(image.pm)
    if sched.runtime:
        stats["cycles_per_setpoint"] = layout.cycles_per_setpoint()
    image = replace(image, metadata={**image.metadata, "stats": stats})
    return Compiled(filename, lowered.source_hash, lowered.program, optimised, pass_stats,
                    sched, layout, image, annotations, lowered.diagnostics, options, stats)


def program_metadata(filename: str, source_hash: str, options: Options, stats: dict) -> dict:
    """The container's metadata block: producer, source, the options that made it, stats."""
    return {
        "producer": f"apacc {__version__}",
        "source": filename,
        "source_sha256": source_hash,
        "options": {"scheduler": options.scheduler, "registers": options.registers,
                    "fold": options.fold, "defines": dict(options.defines),
                    "pipeline": list(options.pipeline)},
        "stats": stats,
        **machine_record(options.machine),  # none for the APAC (docs/explore.md)
    }


def program_stats(sched: ProgramSchedule, options: Options) -> dict:
    """The figures of `apacc compile --stats` for one whole set point (each tick-block
    figure counted N times, plus the jump back).  A program with runtime structure also
    gets `pinned_registers` and per-block detail under `blocks`: the scheduled ops
    (on-chip sin/cos spliced, state copies included), IB reads and OB writes."""
    totals = dict.fromkeys(("schedule_cycles", "lower_bound", "resource_bound",
                            "critical_path_bound"), 0)
    counts = dict.fromkeys(("mul_ops", "add_ops", "neg_ops", "inputs", "outputs"), 0)
    per_block = {}
    for b in sched.blocks:
        s = b.schedule
        scheduled = op_counts(b.graph)
        per_block[b.name] = {
            "cycles": s.length, "repeat": b.repeat, "lower_bound": s.bounds.value,
            "scheduler": s.scheduler, "solver_status": solver_status(s), "copies": b.copies,
            "moved": len(b.moved),
            **{k: scheduled[k] for k in ("mul_ops", "add_ops", "inputs", "outputs")},
        }
        for key, value in (("schedule_cycles", s.length), ("lower_bound", s.bounds.value),
                           ("resource_bound", s.bounds.resource),
                           ("critical_path_bound", s.bounds.critical_path)):
            totals[key] += b.repeat * value
        for key in counts:
            counts[key] += b.repeat * scheduled[key]
    if len(sched.blocks) > 1:
        for key in totals:
            totals[key] += 1  # the jump back to the set-point block
    main = sched.blocks[-1].schedule
    cycles = totals["schedule_cycles"]
    proven = sum(b.repeat * b.schedule.best_bound for b in sched.blocks) + len(sched.blocks) - 1
    stats = {
        **counts,
        "constants": sched.pool.pinned_constants + len(sched.streamed),
        "constants_pinned": sched.pool.pinned_constants,
        "constants_streamed": len(sched.streamed),
        **totals,
        "registers_used": sched.registers_used,
        "register_budget": options.registers or options.machine.registers,
        "scheduler": main.scheduler,
        "solver_status": solver_status(main),
        "gap": round((cycles - proven) / cycles, 6) if cycles else 0.0,
    }
    if sched.runtime:
        stats["pinned_registers"] = sched.pool.size
        stats["blocks"] = per_block
    return stats


def solver_status(s: Schedule) -> str:
    """"optimal", "feasible" or "list" (docs/scheduling.md, "CP-SAT model"), with
    ", cut by the wall clock" when a CP-SAT search stopped at the time limit before its
    deterministic limit (the result may then not reproduce)."""
    return s.status + (", cut by the wall clock" if s.cut_by_clock else "")
