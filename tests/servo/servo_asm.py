"""A hand-written servo-shaped APAC program for the closed-loop tests: on-chip interpolation
and a joint PD law, as assembly text (docs/isa.md, "Assembly syntax").

    prologue:  read the constants (the init stream)
    top:       read the segment's 24 words; build the difference tables (interpolation.py)
               lc = N
    tick:      read q[1..6], qd[1..6]; tau_i = Kp_i (q_d,i - q_i) + Kv_i (qd_d,i - qd_i);
               advance the tables; write tau[1..6]
               loop tick; goto top

Every phase is one op list (apacc/servo/oplist.py) run for all six joints at once, issued
round-robin: op s of joint j in word 6 s + j.  A result is then read 6 words after its
issue or later, past the 5-cycle latency, and no word issues both units, so there is no
bus conflict.  `reference_torques` evaluates the same op lists in APAC arithmetic.
"""

from __future__ import annotations

import numpy as np

from apacc import arith
from apacc.backend.asm import assemble
from apacc.machine import APAC
from apacc.servo.interpolation import TICK_UPDATE, setup_oplist
from apacc.servo.oplist import OpList, OpListBuilder

JOINTS = 6
assert JOINTS >= max(APAC.au_latency, APAC.mu_latency)  # the round-robin's premise
TABLE_OF = {"a": "q"}  # the setup's q_0 is the input word a itself


def pd_oplist() -> OpList:
    """tau = kp (q_d - q_meas) + kv (qd_d - qd_meas): inputs q (table), v (table), gains."""
    b = OpListBuilder(("q_meas", "qd_meas", "q", "v", "kp", "kv"))
    b.mul("q_meas", -1.0, out="neg_q")
    b.mul("qd_meas", -1.0, out="neg_qd")
    b.add("q", "neg_q", out="e")
    b.add("v", "neg_qd", out="ev")
    b.mul("e", "kp", out="pe")
    b.mul("ev", "kv", out="pv")
    b.add("pe", "pv", out="tau")
    return b.build(("tau",))


class _Registers:
    def __init__(self):
        self.of: dict = {}

    def __call__(self, key) -> int:
        if key not in self.of:
            self.of[key] = len(self.of)
        return self.of[key]


def servo_pd_program(kp, kv, tick: float, ticks_per_segment: int):
    """(Image, assembly text) of the program above with per-joint gains kp, kv."""
    setup, pd = setup_oplist(tick), pd_oplist()
    reg = _Registers()
    constants: dict[float, int] = {}

    def operand(j: int, x) -> int:
        if isinstance(x, str):
            return reg((j, TABLE_OF.get(x, x)))
        value = float(arith.values(arith.words(x))[0])
        if value not in constants:
            constants[value] = reg(("const", value))
        return constants[value]

    def phase(oplist: OpList, rename=lambda name: name) -> list[str]:
        words = []
        for op in oplist.ops:
            for j in range(JOINTS):
                symbol = "+" if op.kind == "add" else "*"
                out = reg((j, TABLE_OF.get(rename(op.out), rename(op.out))))
                words.append(f"r{out} = r{operand(j, op.a)} {symbol} r{operand(j, op.b)}")
        return words

    setup_words = [f"r{reg((j, TABLE_OF.get(c, c)))} = ib" for j in range(JOINTS)
                   for c in "abcd"]
    setup_words += phase(setup)
    tick_words = [f"r{reg((j, name))} = ib" for name in ("q_meas", "qd_meas")
                  for j in range(JOINTS)]
    tick_words += phase(pd)
    tick_words += phase(TICK_UPDATE, lambda name: name.removesuffix("_next"))
    tick_words += [f"ob = r{reg((j, 'tau'))}" for j in range(JOINTS)]
    gains = []
    for j in range(JOINTS):
        gains += [(reg((j, "kp")), kp[j]), (reg((j, "kv")), kv[j])]
    init = [(r, value) for value, r in constants.items()] + gains
    lines = [f"        r{r} = ib" for r, _ in init]
    lines += ["top:"] + [f"        {w}" for w in setup_words]
    lines += [f"        lc = {ticks_per_segment}", "tick:"] + [f"        {w}" for w in tick_words]
    lines += ["        loop tick", "        goto top"]
    lines += ["        .data " + ", ".join(repr(float(v)) for _, v in init)]
    text = "\n".join(lines) + "\n"
    return assemble(text, "servo_pd.s"), text


def reference_torques(kp, kv, tick: float, setpoint_words: np.ndarray, q_words: np.ndarray,
                      qd_words: np.ndarray, ticks_per_segment: int) -> np.ndarray:
    """The torque words of the program in APAC arithmetic: setpoint_words (K, 6, 4), q and
    qd words (K * N, 6) as the encoders sent them; (K * N, 6) uint32."""
    pd = pd_oplist()
    gains = {"kp": arith.words(np.asarray(kp, dtype=np.float64)),
             "kv": arith.words(np.asarray(kv, dtype=np.float64))}
    out = []
    for k, words in enumerate(np.asarray(setpoint_words, dtype=np.uint32)):
        table = dict(zip(("q", "dq", "d2q", "d3q", "v", "dv", "d2v", "acc", "dacc"),
                         setup_oplist(tick).run_apac(
                             {c: words[:, i] for i, c in enumerate("abcd")}).values(),
                         strict=True))
        for n in range(ticks_per_segment):
            j = k * ticks_per_segment + n
            tau = pd.run_apac({"q_meas": q_words[j], "qd_meas": qd_words[j], "q": table["q"],
                               "v": table["v"], **gains})["tau"]
            out.append(tau)
            updated = TICK_UPDATE.run_apac(table)
            table.update({name.removesuffix("_next"): v for name, v in updated.items()})
    return np.array(out, dtype=np.uint32)
