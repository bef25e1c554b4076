"""Timing rules with hand-written programs (docs/isa.md, "Timing", "Refresh").

Every test runs on both engines (fixture `run`)."""

import pytest

from apacc import arith
from apacc.sim.report import make_report


def values(run_result):
    return [float(v) for v in arith.values(run_result.ob_words)]


def test_dependent_op_in_t_plus_4_sees_old_value_and_in_t_plus_5_the_new(run):
    r = run("""
        .data 1.0, 2.0, 10.0
                r1 = ib                 ; c0
                r2 = ib                 ; c1
                r3 = ib                 ; c2  r3 = 10 (the old value)
                r4 = r1 + r2            ; c3  AU writes r4 = 3 at the end of c7
                r3 = r1 + r2            ; c4  AU writes r3 = 3 at the end of c8
                nop                     ; c5
                nop                     ; c6
                nop                     ; c7
                r5 = r3 * r1            ; c8  = t+4: reads the old r3 (10)
                r6 = r3 * r1            ; c9  = t+5: reads the new r3 (3)
                ob = r3                 ; c10
                nop
                nop
                ob = r5
                ob = r6
                halt
    """)
    assert values(r) == [3.0, 10.0, 3.0]


def test_ob_transfer_in_t_plus_4_reads_old_and_in_t_plus_5_new(run):
    r = run("""
        .data 2.0, 5.0
                r1 = ib                 ; c0
                r2 = ib                 ; c1  r2 = 5
                r2 = r1 * r1            ; c2  MU writes r2 = 4 at the end of c6
                nop                     ; c3
                nop                     ; c4
                nop                     ; c5
                ob = r2                 ; c6  = t+4: old value 5
                ob = r2                 ; c7  = t+5: new value 4
                halt
    """)
    assert values(r) == [5.0, 4.0]


def test_ib_transfer_is_readable_in_the_next_cycle_and_ob_in_the_same_word_reads_old(run):
    r = run("""
        .data 1.0, 2.0
                r7 = ib                 ; r7 = 1
                r7 = ib | ob = r7       ; sends the old r7 (1), then r7 = 2
                ob = r7                 ; 2
                halt
    """)
    assert values(r) == [1.0, 2.0]


def test_pipelines_keep_draining_during_type2_words_and_halt(run):
    r = run("""
        .data 3.0
                r1 = ib
                r2 = r1 + r1 | r3 = r1 * r1
                halt
    """)
    assert r.end == "halt" and r.total_cycles == 3
    assert arith.word_value(r.registers[2]) == 6.0 and arith.word_value(r.registers[3]) == 9.0
    assert r.message == "program halted after 3 cycles"


def dense(words: int) -> str:
    """Two IB reads, then `words` words each issuing both units, then an IB read that finds
    the host exhausted."""
    body = "        r3 = r1 + r2 | r4 = r1 * r2\n" * words
    return ".data 1.5, 2.0\n        r1 = ib\n        r2 = ib\n" + body + "        r5 = ib\n"


def test_both_units_every_cycle_for_1000_cycles_refresh_off(run):
    r = run(dense(1000), refresh=False)
    rep = make_report(r)
    assert (r.counters.au_issues, r.counters.mu_issues, r.counters.type1) == (1000, 1000, 1000)
    w = rep["issue_window"]
    assert w["cycles"] == 1000
    assert w["au_utilization"] == w["mu_utilization"] == 1.0
    assert w["mflops"] == 4.0
    assert rep["refresh_cycles"] == 0 and rep["total_cycles"] == 1002


def test_refresh_steals_exactly_one_cycle_in_16(run):
    r = run(dense(960))
    w = make_report(r)["issue_window"]
    assert (w["first_cycle"], w["last_cycle"], w["cycles"]) == (2, 1025, 1024)
    assert w["refresh_cycles"] == 64
    assert w["au_utilization"] == w["mu_utilization"] == 15 / 16
    assert w["mflops"] == 4.0 * 15 / 16
    assert w["au_utilization_no_refresh"] == 1.0
    # 1,000 dense words: refresh cycles 15, 31, ..., 1055 fall among the issue cycles
    r = run(dense(1000))
    rep = make_report(r)
    assert rep["refresh_cycles"] == 66 and rep["total_cycles"] == 1068
    assert rep["issue_window"]["cycles"] == 1066


def test_refresh_cycles_are_the_cycles_c_mod_16_equal_15(run):
    r = run(".data 1.0\n        r1 = ib\n" + "        nop\n" * 28 + "        halt\n")
    # 30 words run in cycles 0..14 and 16..30; cycle 15 is refresh
    assert r.total_cycles == 31 and r.counters.refresh == 1
    # a 31st word runs in cycle 32, after the second refresh cycle (31)
    r = run(".data 1.0\n        r1 = ib\n" + "        nop\n" * 29 + "        halt\n")
    assert r.total_cycles == 33 and r.counters.refresh == 2


@pytest.mark.parametrize("refresh", [True, False])
def test_cycle_counts_add_up(run, refresh):
    r = run(dense(100), refresh=refresh)
    k = r.counters
    assert k.total == k.type1 + k.type2 + k.stall + k.refresh == r.total_cycles
