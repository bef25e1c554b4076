"""The cycle-level APAC simulator (docs/simulator.md).

`simulate(image, ...)` runs one program on one host stream and returns a `SimRun`;
`simulate_batch(image, input_words, ...)` runs many independent streams of a program
without data-dependent branches at once, bit-identical to `simulate`.
"""

from apacc.sim.batch import simulate_batch
from apacc.sim.run import SimRun, simulate

__all__ = ["SimRun", "simulate", "simulate_batch"]
