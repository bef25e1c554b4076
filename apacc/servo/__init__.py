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

from apacc.servo.closed_loop import (
    LoopResult,
    format_loop_table,
    loop_report,
    run_closed_loop,
    run_closed_loops,
)
from apacc.servo.controllers import ComputedTorque, JointPD, SetpointState
from apacc.servo.plant import Plant
from apacc.servo.sincos import sincos_apac, sincos_float64
from apacc.servo.trajectory import Trajectory, default_trajectory
from apacc.servo.trajectory_csv import format_trajectory, read_trajectory

__all__ = [
    "ComputedTorque",
    "JointPD",
    "LoopResult",
    "Plant",
    "SetpointState",
    "Trajectory",
    "default_trajectory",
    "format_loop_table",
    "format_trajectory",
    "loop_report",
    "read_trajectory",
    "run_closed_loop",
    "run_closed_loops",
    "sincos_apac",
    "sincos_float64",
]
