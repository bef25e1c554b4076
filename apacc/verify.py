"""End-to-end checks of a compiled program (docs/verify.md).

Every program is checked twice, as STYLE.md asks of hardware models:

1. the simulator, run in batch mode on the program's own words, against the optimised
   block program evaluated in APAC arithmetic (`apacc.ir.blocks.evaluate_blocks`, state
   threaded through every set point and tick): the output words must be
   **bit-identical**;
2. the simulator against the unoptimised block program in float64, and, for the
   Newton-Euler example, against the independent numpy dynamics (`apacc.dynamics.rne`),
   within the float32 tolerance below.

A sample is one stream of set points from the program's initial state: one set point for
a program without state or a tick block, else `setpoints` (default 3) with every tick.

Tolerance.  Every AU or MU result is truncated toward zero, losing less than one unit in
the 24th significant bit of the larger operand, and every input is rounded to float32.  To
first order the error of an output is then at most `(2 * depth + 2) * 2**-23 * M`, where
`depth` is the longest chain of operations in the block's graph (on-chip sin/cos
spliced) and `M` the output evaluated with every input, constant, state and intermediate
replaced by its absolute value (sums of magnitudes, not magnitudes of sums, so
cancellation cannot hide an error).  A block program is checked one block run at a time:
each run of the unoptimised block in float64 starts from the states the chip holds at its
entry (the APAC run's), so the bound is that of one run, not of the whole stream (whose
errors a difference table or an integrator may amplify without bound).  An on-chip sin
or cos enters M as CUT_MAGNITUDE, not through its op sequence, whose range reduction
cancels exactly (its magnitudes would make the bound meaningless): 2u * 4 covers the
method's error in APAC arithmetic, < 3.5e-7 (docs/servo.md, "On-chip sin and cos").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import networkx as nx
import numpy as np

from apacc import arith
from apacc.backend.blockmap import BlockMap
from apacc.backend.image import with_streamed
from apacc.dynamics import puma560, rne
from apacc.ir import graph as ir
from apacc.ir import onchip
from apacc.ir.blocks import BlockProgram, evaluate_blocks, is_transfer, state_name
from apacc.ir.evaluate import evaluate_float64
from apacc.robots import reference as robot_reference
from apacc.servo.sincos import sincos_float64
from apacc.sim import simulate_batch

UNIT_ROUNDOFF = 2.0**-23
CUT_MAGNITUDE = 4.0  # 2 * 2**-23 * 4 = 9.5e-7 > 3.5e-7, docs/servo.md's chip sin/cos error
JOINT_FAMILIES = ("q", "qd", "q_d", "qd_d", "qdd_d", "c", "s")


@dataclass(frozen=True)
class OutputCheck:
    """One output's comparison over all samples."""

    name: str
    mismatched_words: int  # samples whose simulator word differs from the APAC-arithmetic IR
    max_abs_error: float  # simulator vs float64 reference
    max_rel_error: float  # the same, relative to the output's magnitude bound M
    max_ratio: float  # worst error / tolerance (<= 1 passes)

    @property
    def ok(self) -> bool:
        return self.mismatched_words == 0 and self.max_ratio <= 1.0


@dataclass
class Verification:
    """The result of `verify_program`: one row per output and reference."""

    samples: int
    bit_exact: list[OutputCheck] = field(default_factory=list)
    dynamics: list[OutputCheck] = field(default_factory=list)
    dynamics_note: str = ""

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.bit_exact + self.dynamics)

    def format(self) -> str:
        lines = [f"{self.samples} samples; simulator vs IR in APAC arithmetic (bit-exact) "
                 "and vs IR in float64 (tolerance: docs/verify.md)",
                 f"{'output':<10} {'word mismatches':>15} {'max abs err':>12} "
                 f"{'max rel err':>12} {'err/tol':>8}"]
        for title, rows in (("IR", self.bit_exact), ("dynamics", self.dynamics)):
            if title == "dynamics":
                if not rows:
                    lines.append(f"dynamics: {self.dynamics_note}")
                    continue
                lines.append("simulator vs apacc.dynamics.rne (float64)")
            for c in rows:
                lines.append(f"{c.name:<10} {c.mismatched_words:>15} {c.max_abs_error:>12.3e} "
                             f"{c.max_rel_error:>12.3e} {c.max_ratio:>8.3f}")
        lines.append("PASS" if self.ok else "FAIL")
        return "\n".join(lines)


def sample_inputs(names, n: int, seed: int = 0) -> dict[str, np.ndarray]:
    """Reproducible random set points for inputs named `names`, rounded to float32.

    Names of the N-E example get physical values: joint angles in [-pi, pi], speeds in
    [-2, 2] rad/s, desired values near the measured ones, c and s the cosine and sine of
    q; any other input is uniform in [-1, 1]."""
    rng = np.random.default_rng(seed)
    out = {}
    indices = sorted({name.partition("[")[2] for name in names})
    joints = {index: rng.uniform(-np.pi, np.pi, n) for index in indices}
    for name in names:
        family, _, index = name.partition("[")
        out[name] = arith.values(arith.words(_sample(family, joints[index], rng)))
    return out


def _sample(family: str, q: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Values for one input of the family `family` whose joint angle is q."""
    n = len(q)
    if family == "q":
        return q
    if family == "c":
        return np.cos(q)
    if family == "s":
        return np.sin(q)
    if family == "q_d":
        return q + rng.uniform(-0.05, 0.05, n)
    if family == "qdd_d":
        return rng.uniform(-5, 5, n)
    if family in ("qd", "qd_d"):
        return rng.uniform(-2, 2, n)
    return rng.uniform(-1, 1, n)


def compare(name, sim_words, apac_words, reference, tol, magnitude) -> OutputCheck:
    got = arith.values(sim_words)
    err = np.abs(got - reference)
    return OutputCheck(
        name=name,
        mismatched_words=int(np.count_nonzero(sim_words != apac_words)) if apac_words is not None
        else 0,
        max_abs_error=float(err.max(initial=0.0)),
        max_rel_error=float((err / np.maximum(magnitude, np.finfo(float).tiny)).max(initial=0.0)),
        max_ratio=float((err / tol).max(initial=0.0)),
    )


def verify_program(compiled, samples: int = 1000, seed: int = 0,
                   setpoints: int = 3, robot=None) -> Verification:
    """Run `compiled` (an `apacc.compiler.Compiled`) on `samples` random streams, each of
    `setpoints` set points with every tick (one set point for a program without state or
    a tick block: its set points are independent), in batch mode.

    The dynamics reference is the robot description in the program's metadata (a program
    `apacc gen` wrote) or `robot` (an `apacc.robots.Description`, `verify --robot`), else
    the N-E example's PUMA 560 (docs/robots.md, "Verifying against the description")."""
    program, lowered = compiled.optimised, compiled.lowered_program
    runs = setpoints if compiled.program.runtime else 1
    check = robot_check(compiled, robot)
    sp, tk = stream_inputs(lowered, runs, samples, seed, check)
    bmap = BlockMap.from_image(compiled.image)
    rows = bmap.input_rows({n: _flat(a) for n, a in sp.items()},
                           {n: _flat(a) for n, a in tk.items()})
    image = compiled.image
    words = with_streamed(image, arith.words(rows)).reshape(runs, samples, -1)
    sim = simulate_batch(image, words.transpose(1, 0, 2).reshape(samples, -1),
                         machine=compiled.options.machine)
    sim = sim.reshape(samples, runs, -1).transpose(1, 0, 2).reshape(runs * samples, -1)
    got = _named(*bmap.split_outputs(sim), runs, samples)
    entries: list = []
    apac = evaluate_blocks(program, sp, tk, setpoints=runs, trace=entries)
    ref, mag, depth = float64_runs(lowered, sp, tk, entries)
    result = Verification(samples * runs)
    for name in got:
        tol = (2 * depth[name] + 2) * UNIT_ROUNDOFF * mag[name] + np.finfo(np.float32).tiny
        result.bit_exact.append(compare(name, got[name], _pick(apac, name), ref[name], tol,
                                        mag[name]))
    first = {n: a[0] for n, a in sp.items()}
    reference: dict[str, np.ndarray] | None
    if check is not None:
        reference, note = robot_reference.torques(check, first), check.note
    else:
        reference, note = newton_euler_reference(compiled, first)
    result.dynamics_note = note
    if reference is not None:
        for name in image.outputs:
            m = mag[name][0]
            tol = (2 * depth[name] + 2) * UNIT_ROUNDOFF * m + np.finfo(np.float32).tiny
            result.dynamics.append(compare(name, got[name][0], None, reference[name], tol, m))
    return result


def float64_runs(lowered: BlockProgram, sp, tk, entries):
    """Per output (I/O-map name, (K, B)): the unoptimised block in float64, its magnitude
    bound M and its chain depth, each block run started from the chip's states at its
    entry (`entries`, the trace of the APAC run), so the bound is that of one run."""
    blocks = {b.name: onchip.prepare(b.graph) for b in lowered.blocks}
    absolute = {b.name: onchip.prepare(_absolute(b.graph)) for b in lowered.blocks}
    depth = {b.name: nx.dag_longest_path_length(b.graph) for b in lowered.spliced().blocks}
    ref: dict[str, list] = {}
    mag: dict[str, list] = {}
    depths: dict[str, int] = {}
    for name, k, n, state in entries:
        block = lowered.setpoint if n is None else lowered.tick
        assert block is not None  # a tick entry: the program has a tick block
        given = {i: (sp[i][k] if n is None else tk[i][k, n]) for i in block.inputs()}
        given |= {state_name(x): np.broadcast_to(v, _batch(given, state)) for x, v in
                  state.items()}
        suffix = "" if n is None else f"@{n + 1}"
        for out, value in onchip.evaluate_cut(blocks[name], given, evaluate_float64,
                                              sincos_float64).items():
            if not is_transfer(out):
                continue
            ref.setdefault(out + suffix, []).append(value)
            depths[out + suffix] = depth[name]
        for out, value in onchip.evaluate_cut(absolute[name],
                                              {i: np.abs(v) for i, v in given.items()},
                                              evaluate_float64, _cut_magnitude).items():
            if is_transfer(out):
                mag.setdefault(out + suffix, []).append(value)
    return ({o: np.stack(v) for o, v in ref.items()}, {o: np.stack(v) for o, v in mag.items()},
            depths)


def _cut_magnitude(argument: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """M of an on-chip cos and sin: |cos|, |sin| <= 1, taken as CUT_MAGNITUDE so that the
    2u * M an input's rounding adds covers the method's error in APAC arithmetic."""
    m = np.full(np.shape(argument), CUT_MAGNITUDE)
    return m, m


def _batch(given: dict, state: dict) -> tuple[int, ...]:
    shapes = [np.shape(v) for v in (*given.values(), *state.values()) if np.ndim(v)]
    return shapes[0] if shapes else (1,)


def robot_check(compiled, robot=None):
    """The robot the program is checked against (`verify_program`), or None."""
    g = compiled.lowered_program.setpoint.graph
    constants = {g.nodes[c]["name"]: g.nodes[c]["value"] for c in ir.constants(g)
                 if g.nodes[c].get("name")}
    if robot is not None:
        return robot_reference.check_from_program(robot, compiled.lowered_program.setpoint
                                                  .inputs(), constants)
    embedded = compiled.image.metadata.get("robot")
    return None if embedded is None else robot_reference.check_from_metadata(embedded, constants)


def stream_inputs(program: BlockProgram, setpoints: int, samples: int, seed: int,
                  check=None):
    """Random inputs of `samples` streams of `setpoints` set points (`sample_inputs`, or
    the robot's own sampler when there is a `check`): set-point input -> (K, B) values,
    tick input -> (K, N, B)."""
    names = program.setpoint.inputs()
    sp = (robot_reference.sample_inputs(check, names, setpoints * samples, seed) if check
          else sample_inputs(names, setpoints * samples, seed))
    sp = {n: a.reshape(setpoints, samples) for n, a in sp.items()}
    tk = {}
    if program.tick:
        shape = (setpoints, program.ticks, samples)
        tk = {n: a.reshape(shape) for n, a in
              sample_inputs(program.tick.inputs(), int(np.prod(shape)), seed + 1).items()}
    return sp, tk


def _flat(a: np.ndarray) -> np.ndarray:
    """(K, B) or (K, N, B) -> (K * B,) or (K * B, N): streams as consecutive rows."""
    return np.moveaxis(a, -1, 1).reshape(a.shape[0] * a.shape[-1], *a.shape[1:-1])


def _named(setpoint: dict, tick: dict, runs: int, samples: int) -> dict[str, np.ndarray]:
    """Simulator outputs by I/O-map name: (K, B) each, a tick output per tick as NAME@n."""
    out = {n: a.reshape(runs, samples) for n, a in setpoint.items()}
    for n, a in tick.items():
        a = a.reshape(runs, samples, -1)
        out.update({f"{n}@{t + 1}": a[:, :, t] for t in range(a.shape[2])})
    return out


def _pick(run, name: str) -> np.ndarray:
    """One output of an `evaluate_blocks` run, by I/O-map name, as (K, B)."""
    base, _, tick = name.partition("@")
    return run.tick[base][:, int(tick) - 1] if tick else run.setpoint[base]


def _absolute(g: nx.DiGraph) -> nx.DiGraph:
    """g with every constant replaced by its absolute value and every negation by a
    multiply by 1: evaluated on absolute inputs, a sum of magnitudes."""
    m = g.copy()
    one = ir.add_node(m, "const", value=1.0)
    for n in ir.nodes_of(m, "const"):
        m.nodes[n]["value"] = abs(m.nodes[n]["value"])
    for n in ir.nodes_of(m, "neg"):
        m.nodes[n]["op"] = "mul"
        m.nodes[n]["args"] = (*m.nodes[n]["args"], one)
        m.add_edge(one, n)
    return m


def newton_euler_reference(compiled, inputs) -> tuple[dict | None, str]:
    """tau from `apacc.dynamics.rne` for a program with the N-E example's inputs and outputs,
    with the control law of Eq. 13 applied to the sampled inputs (Kp, Kv read from the
    program's constants); (None, why not) for any other program."""
    robot = puma560()
    n = len(robot.a)
    joints = range(1, n + 1)
    needed = {f"{f}[{i}]" for f in JOINT_FAMILIES for i in joints}
    outputs = [f"tau[{i}]" for i in joints]
    if not needed <= set(inputs) or sorted(compiled.image.outputs) != sorted(outputs):
        return None, "not the N-E example's inputs and outputs: no dynamics reference"
    if compiled.options.defines:
        return None, "skipped: -D changes the model the dynamics reference holds"
    g = compiled.lowered_program.setpoint.graph
    gains = {g.nodes[c]["name"]: g.nodes[c]["value"] for c in ir.constants(g)}
    if "Kp" not in gains or "Kv" not in gains:
        return None, "no constants named Kp and Kv: no dynamics reference"
    col = {f: np.stack([inputs[f"{f}[{i}]"] for i in joints], axis=1) for f in JOINT_FAMILIES}
    qdd = col["qdd_d"] + gains["Kv"] * (col["qd_d"] - col["qd"]) + gains["Kp"] * (
        col["q_d"] - col["q"])
    q = np.arctan2(col["s"], col["c"])
    tau = rne(robot, q, col["qd"], qdd)
    return {f"tau[{i}]": tau[:, i - 1] for i in joints}, "PUMA 560, Eqs. 3-9 and 13"
