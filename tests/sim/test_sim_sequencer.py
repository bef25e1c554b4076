"""Branches, conditions, PCS and LC with hand-written programs (docs/isa.md, "Type 2",
"Program counter stack", "Loop counter", "Halt")."""

import pytest
from simhelpers import fault_of

from apacc import arith

FLAG_PROGRAM = """
    .data {a}, {b}, 7.0, 9.0
            r1 = ib
            r2 = ib
            r7 = ib                 ; 7: the branch was taken
            r9 = ib                 ; 9: it was not
            r3 = r1 + r2            ; c4: the flags follow this add from the end of c8
            nop
            nop
            nop
            {early}
            goto yes if {cond}      ; c9 = t+5
            ob = r9
            halt
    yes:    ob = r7
            halt
"""


def outcome(run, a, b, cond, early="nop"):
    r = run(FLAG_PROGRAM.format(a=a, b=b, cond=cond, early=early))
    assert r.end == "halt"
    return {7.0: "taken", 9.0: "not taken"}[float(arith.values(r.ob_words)[0])]


@pytest.mark.parametrize(("a", "b", "holds"), [
    (1.0, 2.0, "add_pos"), (1.0, -3.0, "add_neg"), (2.5, -2.5, "add_zero")])
@pytest.mark.parametrize("cond", ["add_pos", "add_neg", "add_zero"])
def test_conditional_jump_on_each_flag_and_inverted(run, a, b, holds, cond):
    want = "taken" if cond == holds else "not taken"
    assert outcome(run, a, b, cond) == want
    assert outcome(run, a, b, "!" + cond) == ("not taken" if want == "taken" else "taken")


def test_flags_say_zero_before_any_add_and_follow_the_add_only_at_t_plus_5(run):
    # the branch in c8 (= t+4) still sees the reset flags, "zero"
    program = FLAG_PROGRAM.replace("            {early}\n            goto yes if {cond}",
                                   "            goto yes if {cond}\n            nop")
    assert outcome(run, 1.0, 2.0, "add_zero", early="") == "taken"
    assert outcome(run, 1.0, 2.0, "add_pos") == "taken"
    r = run(program.format(a=1.0, b=2.0, cond="add_zero", early=""))
    assert float(arith.values(r.ob_words)[0]) == 7.0


def test_mu_results_do_not_touch_the_flags(run):
    r = run("""
        .data -3.0, 2.0, 7.0, 9.0
                r1 = ib
                r2 = ib
                r7 = ib
                r9 = ib
                r3 = r1 + r2 | r4 = r2 * r2   ; add -1 sets the flags negative
                r5 = r2 * r2                  ; a positive product changes nothing
                nop
                nop
                nop
                nop
                goto yes if add_neg
                ob = r9
                halt
        yes:    ob = r7
                halt
    """)
    assert list(arith.values(r.ob_words)) == [7.0]


def test_fifo_conditions(run):
    # 40 words sent: after the first read the IB is topped up to 32 (full); never empty
    # until the host is done; OB is drained at once, so it is empty at every cycle start
    text = """
        .data 1.0
                r1 = ib
                goto a if ib_full
                halt
        a:      goto b if !ib_empty
                halt
        b:      goto c if ob_empty
                halt
        c:      goto d if !ob_full
                halt
        d:      ob = r1
                halt
    """
    r = run(text, ib_words=[2.0] * 40)
    assert list(arith.values(r.ob_words)) == [1.0]
    r = run(text, ib_words=[2.0] * 20)  # 20 left after the first read: not full
    assert r.ob_words == [] and r.end == "halt"


def test_ib_empty_condition_when_the_host_is_done(run):
    r = run("""
        .data 4.0
                r1 = ib
                goto done if ib_empty
                halt
        done:   ob = r1
                halt
    """)
    assert list(arith.values(r.ob_words)) == [4.0]


def test_ob_conditions_with_a_slow_host():
    from simhelpers import asm

    from apacc.sim import simulate

    image = asm("""
        .data 1.0, 2.0
                r1 = ib
                r2 = ib
                lc = 40
        put:    ob = r1
                goto full if ob_full
                loop put
                halt
        full:   ob = r2             ; stalls until the host takes a word
                halt
    """)
    r = simulate(image, host=0.01)  # the host takes a word every 100 cycles
    # the OB fills up before 40 passes, the branch sees it full
    assert list(arith.values(r.ob_words))[-1] == 2.0 and len(r.ob_words) < 41
    assert r.counters.stall > 0
    fast_host = simulate(image)
    assert list(arith.values(fast_host.ob_words)) == [1.0] * 40


def test_call_and_return_three_deep(run):
    r = run("""
        .data 1.0, 2.0, 3.0, 4.0
                r1 = ib
                r2 = ib
                r3 = ib
                r4 = ib
                call f1
                ob = r4
                halt
        f1:     ob = r1 | call f2
                ret
        f2:     ob = r2 | call f3
                ret
        f3:     ob = r3 | ret
    """)
    assert r.end == "halt"
    assert list(arith.values(r.ob_words)) == [1.0, 2.0, 3.0, 4.0]


def test_fourth_nested_call_faults():
    message = fault_of("""
                call f1
                halt
        f1:     call f2
                ret
        f2:     call f3
                ret
        f3:     call f4
                ret
        f4:     ret
    """)
    assert message == ("fault: PCS overflow at cycle 3, pc 6 [call L8]: all 4 PCS entries "
                       "are in use (return addresses 1, 3, 5)")


def test_return_on_an_empty_stack_faults():
    assert fault_of("        nop\n        ret\n") == (
        "fault: PCS underflow at cycle 1, pc 1 [ret]: return with only the PC on the stack")


def test_conditional_return_and_halt(run):
    r = run("""
        .data 1.0
                r1 = ib
                call f
                ob = r1
                halt if !always          ; never
                halt
        f:      ret if ib_full           ; the IB is empty: not taken
                ret
    """)
    assert r.end == "halt" and len(r.ob_words) == 1


def test_lc_28_and_loop_runs_the_body_28_times(run):
    r = run("""
        .data 1.0
                r1 = ib
                lc = 28
        body:   ob = r1
                loop body
                halt
    """)
    assert len(r.ob_words) == 28
    assert r.total_cycles == 2 + 28 * 2 + 1 + (2 + 28 * 2 + 1) // 16


def test_loop_with_lc_zero_wraps_to_65536_passes():
    from simhelpers import asm

    from apacc.sim import simulate

    r = simulate(asm("""
        .data 1.0
                r1 = ib
        body:   ob = r1
                loop body
                halt
    """), engine="fast", refresh=False)
    assert len(r.ob_words) == 65536


def test_jump_to_an_address_and_no_delay_slot(run):
    r = run("""
        .data 1.0, 2.0
                r1 = ib
                r2 = ib
                goto 5
                ob = r1              ; skipped: no delay slot
                halt
                ob = r2              ; address 5
                halt
    """)
    assert list(arith.values(r.ob_words)) == [2.0]
