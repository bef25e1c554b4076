"""Simulator speed: simulated M-cycles per second (default mode) and sample-cycles per second
(batch mode) on long runs (docs/simulator.md, "Speed").

    /work/venv/bin/python bench/sim_speed.py            # or: python bench/sim_speed.py --quick

Programs: the compiled N-E servo program (examples/ne_dynamics.apl, compiled here with the
default options), examples/dot3.s, and a synthetic dense loop that issues both units in
every word but its IB and OB transfers.  "first run" includes compiling the simulator's
blocks; "best" is the best of the repeats (blocks cached).  Timing is wall clock on a
shared machine: compare runs made at the same time.  The targets (issue 3): 1,000,000
M-cycles/s default, 50,000,000 sample-cycles/s batch.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

from apacc import arith
from apacc.backend.asm import assemble
from apacc.sim import simulate, simulate_batch
from apacc.sim.hostio import default_inputs, input_words

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def dense_loop(ops: int = 200, seed: int = 1) -> str:
    """Assembly: 16 inputs, `ops` words each issuing an add and a multiply over registers
    written at least 5 cycles before, 8 outputs, loop."""
    rng = np.random.default_rng(seed)
    consts = ", ".join(f"{v:.6f}" for v in rng.choice([-1, 1], 8) * rng.uniform(0.6, 0.95, 8))
    lines = [f".data {consts}"] + [f"        r{200 + k} = ib" for k in range(8)] + ["top:"]
    lines += [f"        r{k} = ib" for k in range(16)]
    ready, written = list(range(16)), []
    for t in range(ops):
        a, b = rng.choice(ready, 2, replace=False)
        da, dm = 16 + (2 * t) % 150, 17 + (2 * t) % 150
        lines.append(f"        r{da} = r{a} + r{b} | r{dm} = r{rng.choice(ready)} * "
                     f"r{200 + rng.integers(8)}")
        written += [(t, da), (t, dm)]
        ready = list(range(16)) + [d for s, d in written if s <= t - 4][-60:]
    outs = [d for _, d in written[-40:-20]][:8]
    lines += [f"        ob = r{d}" for d in outs[:-1]] + [f"        ob = r{outs[-1]} | goto top"]
    return "\n".join(lines) + "\n"


def servo_image():
    from apacc.compiler import compile_text

    path = os.path.join(ROOT, "examples", "ne_dynamics.apl")
    with open(path) as f:
        return compile_text(f.read(), path).image


def timed(fn, repeats: int):
    t0 = time.perf_counter()
    result = fn()
    first = time.perf_counter() - t0
    best = first
    for _ in range(repeats - 1):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return result, first, best


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    scale = 0.2 if args.quick else 1.0
    rows = []
    programs = [("N-E servo (compiled)", servo_image(), None),
                ("dot3.s", assemble(open(os.path.join(ROOT, "examples", "dot3.s")).read(),
                                    "dot3.s"), 6),
                ("dense loop (both units)", assemble(dense_loop(), "dense.s"), 16)]
    for name, image, per_setpoint in programs:
        if per_setpoint is None:
            setpoints = int(3000 * scale)
            stream = dict(setpoints=setpoints)
        else:
            setpoints = int(30000 * scale * 16 / per_setpoint)
            values = np.random.default_rng(0).uniform(-1, 1, setpoints * per_setpoint)
            stream = dict(ib_words=arith.words(values).tolist())
        run, first, best = timed(lambda image=image, stream=stream: simulate(image, **stream),
                                 args.repeats)
        cycles = run.total_cycles
        rows.append(("default", name, f"{cycles:,} cycles", cycles / first, cycles / best,
                     "M-cycles/s"))
        batch = int(4000 * scale) or 1
        if per_setpoint is None:
            words = np.stack([np.asarray(input_words(image, default_inputs(image, 10, seed)),
                                         dtype=np.uint32) for seed in range(batch)])
        else:
            n = 10 * per_setpoint
            words = arith.words(np.random.default_rng(1).uniform(-1, 1, batch * n)).reshape(
                batch, n)
        one = simulate(image, ib_words=words[0].tolist()).total_cycles
        out, first, best = timed(lambda image=image, words=words: simulate_batch(image, words),
                                 args.repeats)
        assert out[0].tolist() == simulate(image, ib_words=words[0].tolist()).ob_words
        rows.append(("batch", name, f"{batch} x {one:,} cycles", batch * one / first,
                     batch * one / best, "M-sample-cycles/s"))
    print(f"{'mode':<8} {'program':<26} {'run':<24} {'first run':>10} {'best':>10}  unit")
    for mode, name, what, first, best, unit in rows:
        print(f"{mode:<8} {name:<26} {what:<24} {first / 1e6:>10.2f} {best / 1e6:>10.2f}  {unit}")
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}, "
          f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    return 0


if __name__ == "__main__":
    sys.exit(main())
