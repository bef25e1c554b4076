"""Register allocation (apacc/sched/regalloc.py): optimal interval colouring with the
constants pinned, checked against a liveness count written here from the rules."""

from collections import Counter

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from schedkit import allocate, check, graphs, scheduled

from apacc.arith import words
from apacc.errors import ScheduleError
from apacc.ir import graph as ir
from apacc.machine import APAC
from apacc.sched.list_sched import list_schedule

WRITE = {"input": 0, "add": APAC.au_write_offset, "mul": APAC.mu_write_offset}


def word(g, c) -> int:
    return int(words(g.nodes[c]["value"])[0])


def pool_words(g, s) -> list[int]:
    """The constants' distinct float32 words in prologue order: one register each."""
    return list(dict.fromkeys(word(g, c) for c in s.constants))


def most_live(g, s) -> int:
    """The most values holding a register in any cycle: a value from the cycle after its
    write through its last read, one cycle if nobody reads it."""
    live = Counter()
    for n, t in s.cycle.items():
        kind = ir.op(g, n)
        if kind not in WRITE:
            continue
        w = t + WRITE[kind]
        reads = [s.cycle[u] for u in ir.users(g, n)]
        live.update(range(w + 1, max(reads) + 1) if reads else [(w + 1) % s.length])
    return max(live.values(), default=0)


@settings(max_examples=40, deadline=None)
@given(graphs(max_ops=150))
def test_allocation_uses_exactly_the_most_live_values(g):
    s = allocate(g, list_schedule(g))
    check(g, s)
    values = {r for n, r in s.register.items() if n not in s.constants}
    assert len(values) == most_live(g, s)
    assert max(s.register.values(), default=-1) == len(pool_words(g, s)) + most_live(g, s) - 1


@settings(max_examples=20, deadline=None)
@given(graphs(max_ops=80))
def test_constants_are_pinned_first_in_prologue_order(g):
    s = allocate(g, list_schedule(g))
    order = pool_words(g, s)
    assert [s.register[c] for c in s.constants] == [order.index(word(g, c))
                                                    for c in s.constants]
    assert set(s.constants) == set(ir.constants(g))


@settings(max_examples=20, deadline=None)
@given(graphs(max_ops=120), st.data())
def test_a_budget_below_the_pressure_names_cycle_and_count(g, data):
    s = list_schedule(g)
    pinned = len(pool_words(g, s))
    need = pinned + most_live(g, s)
    if need <= pinned:
        return
    budget = data.draw(st.integers(pinned, need - 1))
    with pytest.raises(ScheduleError, match=r"register budget \d+ cannot be met: in cycle "
                                            r"\d+ of the setpoint block, \d+ values are live "
                                            r"beside \d+ pinned registers"):
        allocate(g, s, registers=budget)
    allocate(g, s, registers=need)


def test_too_many_constants_for_the_budget_are_streamed():
    """Five constants do not fit four registers: some are read from IB with every set
    point instead (docs/scheduling.md, "Streamed constants"); the pool keeps the rest."""
    g = ir.new_graph()
    for v in range(5):
        ir.add_node(g, "output", (ir.add_node(g, "const", value=float(v)),), name=f"y{v}")
    result = scheduled(g, registers=4)
    assert result.streamed and result.registers_used <= 4
    assert result.pool.size + len(result.streamed) == 5


def test_too_many_pinned_registers_for_a_program_with_state():
    """A program with state streams nothing: its pool must fit the budget."""
    from schedkit import plain

    from apacc.ir.blocks import BlockProgram, StateVar
    from apacc.sched.program import schedule as schedule_program

    g = ir.new_graph()
    for v in range(5):
        ir.add_node(g, "output", (ir.add_node(g, "const", value=float(v)),), name=f"y{v}")
    program = BlockProgram((StateVar("x", 0.0),), plain(g).blocks)
    with pytest.raises(ScheduleError, match="the program pins 6 registers"):
        schedule_program(program, APAC, registers=4)
