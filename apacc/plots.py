"""Pictures for notebooks (the `plot` extra): the schedule as a Gantt chart, utilization.

matplotlib is imported only when a plot is asked for; without it a clear ApaccError says
how to install it.
"""

from __future__ import annotations

from apacc.errors import ApaccError
from apacc.ir import graph as ir
from apacc.machine import PAPER


def _pyplot():
    try:
        import matplotlib

        if matplotlib.get_backend().lower().startswith("qt"):
            matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise ApaccError("error: plotting needs matplotlib: pip install 'apacc[plot]'") from None
    return plt


def plot_schedule(graph, schedule, ax=None):
    """The loop body, cycle by cycle: one row each for the AU, the MU and the type-2 slot;
    each op a one-cycle bar coloured by the source statement (span label) it comes from."""
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(min(24, 4 + schedule.length / 20), 3.2))
    rows = {"add": 2, "mul": 1, "input": 0, "output": 0}
    labels = sorted({_label(graph, n) for n in schedule.cycle})
    cmap = plt.get_cmap("tab20", max(1, len(labels)))
    colour = {label: cmap(i % 20) for i, label in enumerate(labels)}
    for n, t in sorted(schedule.cycle.items()):
        kind = graph.nodes[n]["op"]
        ax.broken_barh([(t, 1)], (rows[kind] - 0.4, 0.8), facecolors=colour[_label(graph, n)],
                       edgecolor="none")
    ax.set_yticks([0, 1, 2], ["type 2 (IB/OB)", "MU", "AU"])
    ax.set_xlim(0, schedule.length)
    ax.set_xlabel("cycle of the loop body")
    ax.set_title(f"{schedule.length} cycles ({schedule.scheduler}), lower bound "
                 f"{schedule.bounds.value}")
    if len(labels) <= 24:
        handles = [plt.Rectangle((0, 0), 1, 1, color=colour[k]) for k in labels]
        ax.legend(handles, labels, fontsize=6, ncol=4, loc="upper center",
                  bbox_to_anchor=(0.5, -0.25), frameon=False)
    return ax.figure


def _label(graph, n: int) -> str:
    span = graph.nodes[n].get("span")
    if span is not None and span.label:
        return span.label
    return graph.nodes[n]["op"] if ir.op(graph, n) in ("input", "output") else "other"


def plot_utilization(report: dict, ax=None):
    """AU, MU and combined utilization of a run beside the paper's 73 % hand schedule."""
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(5, 3))
    both = (report["au_utilization"] + report["mu_utilization"]) / 2
    names = ["AU", "MU", "both"]
    ax.bar(names, [report["au_utilization"], report["mu_utilization"], both],
           color=["tab:blue", "tab:orange", "tab:green"])
    ax.axhline(PAPER.utilization, color="k", linestyle="--", linewidth=1)
    ax.text(2.45, PAPER.utilization, f"paper {PAPER.utilization:.0%}", va="bottom",
            ha="right", fontsize=8)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("fraction of cycles issuing")
    ax.set_title(f"{report['cycles_per_setpoint']:g} cycles per set point, "
                 f"{report['mflops']:.2f} MFLOPS")
    return ax.figure
