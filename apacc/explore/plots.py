"""Figures of a sweep (the `plot` extra; docs/explore.md, "Plots").

One figure, one row of panels per source: cycles per set point against each swept
parameter (every variant a dot, hollow when it is not encodable; the line joins the best
variant at each value; the APAC a star), and the Pareto front of cycles against a cost
(`apacc.explore.pareto`).  Variants without a schedule (infeasible) have no dot.  Drawn
with matplotlib's object interface (no pyplot state), imported only here.
"""

from __future__ import annotations

import io
from pathlib import Path

from apacc.errors import ApaccError
from apacc.explore.pareto import cost_function, pareto_front
from apacc.explore.variant import NOT_ENCODABLE
from apacc.machine import APAC
from apacc.machine_file import FIELDS

FRONT_LABELS = 8
"""Pareto fronts of at most this many points get a label at each point."""
TICKS = 12
"""A parameter swept over at most this many values gets a tick at each."""


def figure_png(rows: list[dict], parameters: list[str], cost: str) -> bytes:
    """The figure (module docstring) as PNG bytes."""
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise ApaccError("error: --plot needs matplotlib: pip install 'apacc[plot]'") from None
    sources = sorted({r["source"] for r in rows})
    ncols = len(parameters) + 1
    fig = Figure(figsize=(3.6 * ncols, 3.2 * len(sources)), layout="constrained")
    axes = fig.subplots(len(sources), ncols, squeeze=False)
    price = cost_function(cost)
    for i, source in enumerate(sources):
        mine = [r for r in rows if r["source"] == source and r["cycles"] is not None]
        for j, p in enumerate(parameters):
            _parameter_panel(axes[i][j], mine, p)
        _pareto_panel(axes[i][-1], mine, price, cost, parameters)
        axes[i][0].set_ylabel(f"{Path(source).name}\ncycles per set point")
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=110, metadata={"Software": None})
    return out.getvalue()


def _is_apac(row: dict) -> bool:
    return all(row[f] == getattr(APAC, f) for f in FIELDS)


def _parameter_panel(ax, rows: list[dict], p: str) -> None:
    from matplotlib.ticker import MaxNLocator

    for encodable in (True, False):
        pts = [r for r in rows if (r["status"] != NOT_ENCODABLE) == encodable]
        if not pts:
            continue
        ax.scatter([r[p] for r in pts], [r["cycles"] for r in pts], s=14, alpha=0.6,
                   facecolors="tab:blue" if encodable else "none", edgecolors="tab:blue",
                   label="encodable" if encodable else "not encodable")
    best: dict[float, int] = {}
    for r in rows:
        best[r[p]] = min(best.get(r[p], r["cycles"]), r["cycles"])
    xs = sorted(best)
    ax.plot(xs, [best[x] for x in xs], color="tab:orange", label="best")
    apac = [r for r in rows if _is_apac(r)]
    if apac:
        ax.scatter([apac[0][p]], [apac[0]["cycles"]], marker="*", s=120, color="tab:red",
                   zorder=3, label="APAC")
    ax.set_xlabel(p)
    if len(xs) <= TICKS:
        ax.set_xticks(xs)
    elif isinstance(getattr(APAC, p), int):
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.grid(alpha=0.3)
    if rows:
        ax.legend(fontsize=7)


def _pareto_panel(ax, rows: list[dict], price, cost: str, parameters: list[str]) -> None:
    priced = [r for r in rows if price(r) is not None]
    ax.scatter([price(r) for r in priced], [r["cycles"] for r in priced], s=12,
               color="0.7", label="variants")
    front = pareto_front(priced, price)
    ax.step([price(r) for r in front], [r["cycles"] for r in front], where="post",
            color="tab:green", marker="o", markersize=4, label="Pareto front")
    if len(front) <= FRONT_LABELS:
        for r in front:
            label = " ".join(f"{p}={r[p]:g}" for p in parameters)
            ax.annotate(label, (price(r), r["cycles"]), fontsize=6, xytext=(3, 3),
                        textcoords="offset points")
    ax.set_xlabel(f"cost: {cost}")
    ax.grid(alpha=0.3)
    if priced:
        ax.legend(fontsize=7)
