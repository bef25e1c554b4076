"""The servo loop around the APAC: host set points, on-chip interpolation and sin/cos, and the
closed-loop simulation of the PUMA 560 (docs/servo.md; issue 7).

Modules, one job each:

- trajectory     -- the host's side: set points, cubic segments, the words sent per set
                    point, the bundled default motion
- trajectory_csv -- reading (and writing) trajectory files, with diagnostics
- interpolation  -- the chip's side: difference tables and forward differencing
- sincos         -- sin and cos of the measured q with adds and multiplies only
- oplist         -- straight-line add/multiply programs in float64 and APAC arithmetic
- plant          -- the arm: RK4 under a zero-order-held torque, ideal encoders
- plant_dynamics -- its forward dynamics as straight-line float code (issue 15)
- straightline   -- straight-line Python from a traced scalar computation
- controllers    -- computed torque (Eq. 13 with Eqs. 3-9) and the PUMA's joint PD
- closed_loop    -- the loop (several controllers in lockstep), its result and report
- plot           -- desired vs actual and the errors (optional matplotlib)
"""

from apacc.lazy import lazy_names

_HOME = {
    "LoopResult": "closed_loop", "format_loop_table": "closed_loop", "loop_report": "closed_loop",
    "run_closed_loop": "closed_loop", "run_closed_loops": "closed_loop",
    "ComputedTorque": "controllers", "JointPD": "controllers", "SetpointState": "controllers",
    "Plant": "plant", "sincos_apac": "sincos", "sincos_float64": "sincos",
    "Trajectory": "trajectory", "default_trajectory": "trajectory",
    "format_trajectory": "trajectory_csv", "read_trajectory": "trajectory_csv",
}
"""Where each public name lives: it is imported on first use (PEP 562), so that the
compiler, which needs only `sincos` (apacc/ir/onchip.py), does not load the loop."""


__getattr__, __dir__ = lazy_names(__name__, _HOME)

__all__ = sorted(_HOME)
