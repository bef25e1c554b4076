"""Pictures of closed-loop runs: desired against actual joint motion and the tracking error of
two controllers (docs/servo.md, "Closed loop").  Needs the optional `plot` extra
(matplotlib), imported only when a plot is drawn; uses no pyplot state.
"""

from __future__ import annotations

import io
import os

from apacc.errors import ApaccError
from apacc.fileio import write_atomic
from apacc.servo.closed_loop import LoopResult

_ERROR_FLOOR = 1e-9  # |e| is drawn as |e| + this; the axis starts at 10 times it
_COLOURS = ("tab:blue", "tab:red")


def plot_loop(result_ct: LoopResult, result_pd: LoopResult, path: str | os.PathLike) -> None:
    """Write a PNG: per joint, q_d and both controllers' q (left) and |q_d - q| on a log
    scale (right).  Written atomically; ApaccError if matplotlib is not installed."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        raise ApaccError("plotting needs matplotlib: pip install 'apacc[plot]'") from None
    runs = (result_ct, result_pd)
    joints = result_ct.q_desired.shape[1]
    figure = Figure(figsize=(12, 2.2 * joints))
    figure.subplots_adjust(left=0.08, right=0.98, top=0.96, bottom=0.05, hspace=0.15, wspace=0.22)
    FigureCanvasAgg(figure)
    axes = figure.subplots(joints, 2, sharex=True, squeeze=False)
    for i in range(joints):
        motion, error = axes[i]
        motion.plot(
            result_ct.time, result_ct.q_desired[:, i], color="black", lw=1.0, label="desired"
        )
        for run, colour in zip(runs, _COLOURS, strict=True):
            motion.plot(
                run.time, run.q_actual[:, i], color=colour, lw=0.9, ls="--", label=run.label
            )
            error.semilogy(
                run.time, abs(run.error[:, i]) + _ERROR_FLOOR, color=colour, lw=0.9, label=run.label
            )
        motion.set_ylabel(f"q[{i + 1}] (rad)")
        error.set_ylabel(f"|e[{i + 1}]| (rad)")
        error.set_ylim(bottom=10 * _ERROR_FLOOR)
    axes[0, 0].legend(loc="best", fontsize="small")
    axes[0, 1].legend(loc="best", fontsize="small")
    axes[0, 0].set_title(f"{result_ct.trajectory}: desired and actual joint angles")
    axes[0, 1].set_title("tracking error")
    axes[-1, 0].set_xlabel("time (s)")
    axes[-1, 1].set_xlabel("time (s)")
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=100, metadata={"Software": None})
    write_atomic(path, buffer.getvalue())
