"""The performance report of one run (docs/simulator.md, "Report").

`make_report(run)` gives a JSON-able dict; `format_report(report)` the same numbers as a text
table.  Three views of the run, each with and without refresh cycles counted:

- whole run: issues over all `total_cycles`;
- per set point (steady state): between the ends of the first and the last set point, so
  the prologue (constants) and the first set point's pipeline fill are left out:
  `cycles_per_setpoint` = (B[n-1] - B[0]) / (n - 1) for set-point end cycles B; with a
  single set point, B[0] itself;
- issue window: from the first to the last cycle that issued a type-1 word.

Utilization is issues per cycle for one unit; MFLOPS counts both units' results at the
machine's cycle time (4.0 at the APAC's peak).  Beside them, the paper's figures for its
hand-scheduled N-E torque program (refresh not counted).
"""

from __future__ import annotations

from apacc.machine import APAC, PAPER, Machine


def make_report(run, machine: Machine = APAC) -> dict:
    """Every figure of `run` (a SimRun) as a flat-ish dict of JSON values."""
    k = run.counters
    total = k.total
    report = {
        "end": run.end,
        "end_message": run.message,
        "arith": "ieee" if run.ieee else "apac",
        "refresh": run.refresh,
        "cycle_ns": machine.cycle_ns,
        "total_cycles": total,
        "active_cycles": k.active,
        "type1_cycles": k.type1,
        "type2_cycles": k.type2,
        "stall_cycles": k.stall,
        "refresh_cycles": k.refresh,
        "au_issues": k.au_issues,
        "mu_issues": k.mu_issues,
    }
    report.update(_rates("", k.au_issues, k.mu_issues, total, machine))
    report.update(_rates("_no_refresh", k.au_issues, k.mu_issues, total - k.refresh, machine))
    report.update(_steady_state(run, machine))
    report["issue_window"] = _window(run, machine)
    report["paper"] = {"us_per_setpoint": PAPER.us_per_torque, "utilization": PAPER.utilization,
                       "mflops": PAPER.mflops, "refresh_counted": False,
                       "what": "hand-scheduled N-E torque computation (the paper, "
                               "'Simulation of Gross Motion for the PUMA Arm')"}
    return report


def _rates(suffix: str, au: int, mu: int, cycles: int, machine: Machine) -> dict:
    def ratio(x):
        return x / cycles if cycles else None

    mflops = (au + mu) / (cycles * machine.cycle_us) if cycles else None
    return {f"au_utilization{suffix}": ratio(au), f"mu_utilization{suffix}": ratio(mu),
            f"utilization{suffix}": ratio((au + mu) / 2), f"mflops{suffix}": mflops}


def _steady_state(run, machine: Machine) -> dict:
    b = run.boundaries
    out: dict[str, float | None] = {"setpoints": len(b)}
    if not b:
        cycles = refresh = au = mu = None
    elif len(b) == 1:
        cycles, refresh, au, mu = b[0].cycle, b[0].refresh, b[0].au_issues, b[0].mu_issues
    else:
        n = len(b) - 1
        cycles = (b[-1].cycle - b[0].cycle) / n
        refresh = (b[-1].refresh - b[0].refresh) / n
        au = (b[-1].au_issues - b[0].au_issues) / n
        mu = (b[-1].mu_issues - b[0].mu_issues) / n
    out["cycles_per_setpoint"] = cycles
    out["us_per_setpoint"] = None if cycles is None else cycles * machine.cycle_us
    busy = None if cycles is None else cycles - refresh
    out["cycles_per_setpoint_no_refresh"] = busy
    out["us_per_setpoint_no_refresh"] = None if busy is None else busy * machine.cycle_us
    for suffix, span in (("", cycles), ("_no_refresh", busy)):
        rates = _rates(suffix, au or 0, mu or 0, span or 0, machine)
        out[f"steady_utilization{suffix}"] = rates[f"utilization{suffix}"]
        out[f"steady_mflops{suffix}"] = rates[f"mflops{suffix}"]
    return out


def _window(run, machine: Machine) -> dict | None:
    if run.first_issue is None:
        return None
    first, last = run.first_issue, run.last_issue
    cycles = last - first + 1
    period = machine.refresh_period
    refresh = (last + 1) // period - first // period if run.refresh else 0
    au, mu = run.counters.au_issues, run.counters.mu_issues
    window = {"first_cycle": first, "last_cycle": last, "cycles": cycles,
              "refresh_cycles": refresh}
    window.update(_rates("", au, mu, cycles, machine))
    window.update(_rates("_no_refresh", au, mu, cycles - refresh, machine))
    return window


def format_report(report: dict) -> str:
    """The report as a text table a person reads (the same numbers as the JSON)."""
    r = report
    lines = [f"APAC simulation: {r['end_message']}",
             f"  arithmetic {r['arith']}, refresh {'on' if r['refresh'] else 'off'}, "
             f"M-cycle {r['cycle_ns']:g} ns", ""]
    total = r["total_cycles"]
    lines.append(_row("cycles", "count", "share"))
    for name, key in (("type 1 (AU/MU issue)", "type1_cycles"),
                      ("type 2 (transfers, sequencing)", "type2_cycles"),
                      ("stall (IB empty / OB full)", "stall_cycles"),
                      ("refresh", "refresh_cycles")):
        lines.append(_row("  " + name, r[key], _pct(r[key] / total if total else None)))
    lines.append(_row("  total", total, ""))
    lines.append("")
    head = ("this run", "refresh not counted", "paper")
    lines.append(_row("whole run", *head[:2]))
    lines.append(_row("  AU issues", r["au_issues"], ""))
    lines.append(_row("  MU issues", r["mu_issues"], ""))
    for name, key in (("  AU utilization", "au_utilization"),
                      ("  MU utilization", "mu_utilization"),
                      ("  both units", "utilization")):
        lines.append(_row(name, _pct(r[key]), _pct(r[key + "_no_refresh"])))
    lines.append(_row("  MFLOPS", _num(r["mflops"]), _num(r["mflops_no_refresh"])))
    lines.append("")
    paper = r["paper"]
    lines.append(_row("per set point (steady state)", *head))
    lines.append(_row("  set points completed", r["setpoints"], ""))
    lines.append(_row("  cycles per set point", _num(r["cycles_per_setpoint"]),
                      _num(r["cycles_per_setpoint_no_refresh"])))
    lines.append(_row("  us per set point", _num(r["us_per_setpoint"]),
                      _num(r["us_per_setpoint_no_refresh"]), _num(paper["us_per_setpoint"])))
    lines.append(_row("  both units", _pct(r["steady_utilization"]),
                      _pct(r["steady_utilization_no_refresh"]), _pct(paper["utilization"])))
    lines.append(_row("  MFLOPS", _num(r["steady_mflops"]), _num(r["steady_mflops_no_refresh"]),
                      _num(paper["mflops"])))
    w = r["issue_window"]
    lines.append("")
    if w is None:
        lines.append("issue window: no type-1 word was issued")
    else:
        lines.append(_row(f"issue window (cycles {w['first_cycle']}..{w['last_cycle']})",
                          *head[:2]))
        lines.append(_row("  cycles", w["cycles"], w["cycles"] - w["refresh_cycles"]))
        for name, key in (("  AU utilization", "au_utilization"),
                          ("  MU utilization", "mu_utilization")):
            lines.append(_row(name, _pct(w[key]), _pct(w[key + "_no_refresh"])))
        lines.append(_row("  MFLOPS", _num(w["mflops"]), _num(w["mflops_no_refresh"])))
    lines.append("")
    lines.append(f"paper: {paper['what']}; refresh not counted.")
    return "\n".join(lines) + "\n"


def _row(name, *cols) -> str:
    return f"{name:<36}" + "".join(f"{str(c):>22}" for c in cols).rstrip()


def _pct(x) -> str:
    return "-" if x is None else f"{100 * x:.2f} %"


def _num(x) -> str:
    return "-" if x is None else f"{x:.2f}"
