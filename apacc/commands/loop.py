"""`apacc loop`: the closed servo loop with the simulated APAC in it (docs/servo.md, "The
servo program in the loop", "Any arm in the loop", "Conditions"; issues 7 and 12).

An arm (the PUMA 560 by default, or any description: --robot) follows a trajectory twice:
driven by a compiled program on the cycle-level simulator (computed torque on the chip: a
servo block program, apacc/servo/apac_controller.py, or a torque program `apacc gen`
writes, apacc/servo/program_controller.py), and by constant-gain joint PD tuned on the
same model (apacc/servo/controllers.py).  The plant (numpy forward dynamics, RK4 well below
the tick) may differ from the controllers' model: another description (--plant), scaled
masses, an unknown payload, friction, quantised and noisy encoders, saturated amplifiers,
a one-tick delay (apacc/servo/conditions.py).  The report: maximum and RMS tracking error
per joint for both, peak torques, the chip's cycles and microseconds per tick, and the
ratio of the maximum errors.  Every input is checked before anything runs; every output file is
written at the end, whole (apacc.fileio.write_atomic).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
from pathlib import Path

import numpy as np

from apacc.cliargs import finite_number, number_list, output_path, whole_number
from apacc.errors import ApaccError, UsageError
from apacc.fileio import write_atomic

BUNDLED = Path(__file__).resolve().parents[2] / "examples" / "ne_servo.apl"


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "loop", help="servo a simulated arm with the simulated APAC and with joint PD",
        description="Close the servo loop around the simulated APAC: every tick the arm's "
                    "encoders go to the compiled servo program on the cycle-level simulator "
                    "and its torques drive the arm (zero-order hold).  The same motion is "
                    "then run with the PUMA's own constant-gain joint PD.  Prints the "
                    "tracking errors of both, the peak torques and the chip's time per tick.")
    p.add_argument("bin", metavar="BIN", nargs="?",
                   help="compiled servo program (.bin); default: compile the bundled "
                        "examples/ne_servo.apl")
    p.add_argument("--trajectory", metavar="FILE.csv",
                   help="set points (time, q[1..6][, qd[1..6]]), docs/servo.md 'Trajectory "
                        "files'; default: the bundled motion (3.75 s)")
    p.add_argument("--json", type=output_path, metavar="FILE", help="write the report as JSON")
    p.add_argument("--plot", type=output_path, metavar="FILE.png",
                   help="draw desired and actual joint angles and both controllers' errors "
                        "(needs matplotlib)")
    p.add_argument("--no-refresh", action="store_true",
                   help="simulate the APAC without PM refresh (the paper's timing figures)")
    p.add_argument("--ticks", type=whole_number(1), metavar="N",
                   help="run only the first N ticks, rounded up to whole set points")
    p.add_argument("--compute-delay", type=finite_number("microseconds", positive=False),
                   default=0.0, metavar="US",
                   help="microseconds from the encoder sample to the new torque, for both "
                        "controllers (the previous torque holds meanwhile; default 0, the "
                        "float64 reference's assumption; the chip's worst tick is printed)")
    p.add_argument("--torque-limit", type=number_list("torque limits (N m)"), metavar="TAU",
                   help="amplifier saturation in N m, one number or one per joint, "
                        "comma-separated, for both controllers (default: none)")
    p.add_argument("--robot", metavar="ROBOT",
                   help="the controllers' model (built-in, .toml or .urdf; docs/robots.md); "
                        "without BIN its torque program is generated and compiled (default: "
                        "the PUMA 560 and examples/ne_servo.apl)")
    p.add_argument("--plant", metavar="ROBOT",
                   help="a different description for the simulated arm (default: --robot)")
    p.add_argument("--mass-scale", type=finite_number("a scale", positive=True), default=1.0,
                   metavar="X", help="the plant's link masses and inertias times X (1.1: a "
                                     "10 %% mass error)")
    p.add_argument("--payload", type=finite_number("kg", positive=False), default=0.0,
                   metavar="KG", help="an unknown payload on the plant's last link")
    p.add_argument("--payload-com", type=_vector, default=(0.0, 0.0, 0.0), metavar="X,Y,Z",
                   help="its centre of mass in the last link's frame (m; default 0,0,0)")
    p.add_argument("--plant-friction", action="store_true",
                   help="the description's viscous and Coulomb friction in the plant")
    p.add_argument("--encoder-bits", type=whole_number(2), metavar="N",
                   help="quantise the measured positions to 2 pi / 2^N")
    p.add_argument("--encoder-noise", type=finite_number("radians", positive=False),
                   default=0.0, metavar="RAD", help="Gaussian noise on the measured positions")
    p.add_argument("--delay-ticks", type=int, choices=(0, 1), default=0,
                   help="1: each torque is applied one tick after the sample it comes from")
    p.add_argument("--saturate", action="store_true",
                   help="saturate the amplifiers at the description's joint torque limits "
                        "(tau_max)")
    p.add_argument("--quiet", action="store_true",
                   help="no progress bars (there are none when stderr is not a terminal)")
    p.set_defaults(run=run)


def _vector(text: str) -> tuple[float, float, float]:
    try:
        values = tuple(float(part) for part in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 3 or not all(abs(v) < float("inf") for v in values):
        raise argparse.ArgumentTypeError(f"expected X,Y,Z (three numbers), got {text!r}")
    return values


def run(args) -> int:
    from apacc.progress import progress
    from apacc.servo import JointPD, default_trajectory, read_trajectory, run_closed_loops
    from apacc.servo.closed_loop import loop_report
    from apacc.servo.conditions import Conditions, plant_model
    from apacc.servo.trajectory import HOME

    description = _description(args.robot or "puma560")
    plant_description = _description(args.plant) if args.plant else description
    if plant_description.n != description.n:
        raise ApaccError(f"--plant {args.plant}: {plant_description.n} joints; the model has "
                         f"{description.n}")
    model = description.robot(friction=False, armature=False)
    if args.trajectory:
        trajectory = read_trajectory(args.trajectory)
    elif args.robot and description.name != "puma560":
        from apacc.servo.trajectory import robot_trajectory

        trajectory = robot_trajectory(description)
    else:
        trajectory = default_trajectory()
    if trajectory.joints != description.n:
        raise ApaccError(f"the trajectory has {trajectory.joints} joints; "
                         f"{description.title or description.name} has {description.n}")
    limit = _limit(args.torque_limit, description.n)
    if args.saturate:
        tau_max = description.limits("tau_max")
        if tau_max is None:
            raise ApaccError(f"--saturate: {description.name} gives no joint torque limits "
                             "(tau_max); use --torque-limit")
        limit = tau_max.tolist()
    delay = args.compute_delay * 1e-6
    if delay >= trajectory.tick:
        raise ApaccError(f"--compute-delay {args.compute_delay:g} us must be shorter than "
                         f"the {trajectory.tick * 1e6:g} us tick")
    if args.plot and importlib.util.find_spec("matplotlib") is None:
        raise ApaccError("--plot needs matplotlib: pip install 'apacc[plot]'")
    if args.ticks is not None:
        trajectory = _first_ticks(trajectory, args.ticks)
    image, program = _program_image(args.bin, args.robot, description)
    controller = _controller(image, program, description.n, trajectory, not args.no_refresh)
    conditions = Conditions(args.mass_scale, args.payload, args.plant_friction,
                            args.encoder_bits, args.encoder_noise, args.delay_ticks,
                            None if limit is None else tuple(np.atleast_1d(limit)))
    plant = plant_model(plant_description, args.mass_scale, args.payload, args.payload_com,
                        friction=args.plant_friction, armature=False)
    loop = {"torque_limit": limit, "compute_delay": delay, "delay_ticks": args.delay_ticks}
    home = trajectory.q[0] if args.robot else HOME  # the PUMA's PD is tuned at HOME
    with progress(trajectory.ticks, "APAC and joint PD", "tick", quiet=args.quiet) as bar:
        apac, pd = run_closed_loops(trajectory, (controller, JointPD(model, home=home)), plant,
                                    encoders=(conditions.encoder(1), conditions.encoder(1)),
                                    **loop, on_tick=bar.update)
    timing = controller.timing()
    report = {**loop_report((apac, pd)), **timing, "program": program,
              "pm_words": len(image.pm), "refresh": not args.no_refresh,
              "cycle_ns": controller.machine.cycle_ns, "torque_limit": limit,
              "compute_delay_us": args.compute_delay, "robot": description.name,
              "plant": plant_description.name, "conditions": conditions.describe(),
              "mass_scale": args.mass_scale, "payload_kg": args.payload,
              "plant_friction": args.plant_friction, "encoder_bits": args.encoder_bits,
              "encoder_noise": args.encoder_noise, "delay_ticks": args.delay_ticks}
    sys.stdout.write(format_report(report, apac, pd, trajectory,
                                   description.title or description.name))
    if args.json:
        write_atomic(args.json, json.dumps(report, indent=2, sort_keys=True) + "\n")
    if args.plot:
        from apacc.servo.plot import plot_loop

        plot_loop(apac, pd, args.plot)
    return 0


def _description(spec: str):
    from apacc.robots import load_description

    return load_description(spec)


def _controller(image, program: str, joints: int, trajectory, refresh: bool):
    """The simulated APAC running `image`: a servo block program or a torque program."""
    from apacc.servo.apac_controller import ApacController, ServoLayout
    from apacc.servo.program_controller import TorqueProgramController

    if not image.metadata.get("blocks"):
        return TorqueProgramController(image, joints, refresh=refresh)
    try:
        layout = ServoLayout.from_image(image)
    except ApaccError as e:
        raise ApaccError(f"{program}: error: {e.message}") from None
    if layout.joints != joints:
        raise ApaccError(f"{program}: error: the program servos {layout.joints} joints; "
                         f"the arm has {joints}")
    if layout.ticks != trajectory.ticks_per_segment:
        raise ApaccError(f"{program}: error: the program runs {layout.ticks} ticks per set point; "
                         f"the trajectory's set points are {trajectory.ticks_per_segment} "
                         f"ticks apart")
    return ApacController(image, layout, refresh=refresh)


def format_report(report: dict, apac, pd, trajectory, title: str = "PUMA 560") -> str:
    """The report for people: both runs' errors per joint, torques, the chip's timing."""
    from apacc.servo.closed_loop import format_loop_table

    lines = [f"{title} on trajectory {trajectory.name!r}: {trajectory.segments} set points, "
             f"{trajectory.ticks} ticks of {trajectory.tick * 1e3:g} ms",
             f"plant: {report.get('plant', 'puma560')}, "
             f"{report.get('conditions', 'perfect model')}",
             f"servo program {report['program']}: {report['pm_words']} PM words, refresh "
             f"{'on' if report['refresh'] else 'off'}", "",
             "tracking error (rad)", format_loop_table((apac, pd)).rstrip("\n"), "",
             "peak torque (N m)"]
    for run in (apac, pd):
        cells = "".join(f"{x:>11.3e}" for x in run.max_torque_per_joint)
        lines.append(f"{run.label:<23}{cells}")
    us = report["us_per_tick"]
    budget = trajectory.tick * 1e6
    lines += ["", "APAC time per tick (M-cycles, refresh "
              f"{'included' if report['refresh'] else 'off'})",
              f"  worst tick (a set point's first)   {report['cycles_per_setpoint_tick']:>8}",
              f"  worst other tick                   {report['cycles_per_plain_tick']:>8}",
              f"  mean                               {report['mean_cycles_per_tick']:>8.1f}",
              f"  worst at {report['cycle_ns']:g} ns                    {us:>8.1f} us "
              f"({100 * us / budget:.1f} % of the {budget:g} us tick)", "",
              f"PD / computed torque, maximum error: "
              f"{report['error_ratio_pd_to_computed_torque']:.0f} times"]
    return "\n".join(lines) + "\n"


def _program_image(path: str | None, robot: str | None, description):
    """(Image, name) of the controller's program: a .bin, the generated torque program of
    --robot, or the bundled servo example compiled."""
    from apacc.backend.container import load

    if path is not None:
        return load(path), path
    from apacc.compiler import compile_text  # only to compile: a BIN needs none of it

    if robot is not None:
        from apacc.gen import generate

        print(f"generating and compiling the torque program of {robot} (give a BIN to skip "
              "this)", file=sys.stderr)
        name = f"<apacc gen {robot}>"
        return compile_text(generate(description), name).image, name

    if not BUNDLED.is_file():
        raise ApaccError(f"no BIN given and the bundled servo program {BUNDLED} is missing; "
                         "compile one: apacc compile examples/ne_servo.apl -o servo.bin")
    print(f"compiling {BUNDLED.name} (give a BIN to skip this)", file=sys.stderr)
    return compile_text(BUNDLED.read_text(), str(BUNDLED)).image, "examples/ne_servo.apl"


def _limit(values, joints: int):
    if values is None:
        return None
    if len(values) not in (1, joints):
        raise UsageError(f"apacc loop: error: --torque-limit takes one number or {joints} "
                         f"(one per joint), not {len(values)}")
    return values[0] if len(values) == 1 else list(values)


def _first_ticks(trajectory, ticks: int):
    """The trajectory cut to its first `ticks` ticks, rounded up to whole set points."""
    from apacc.servo.trajectory import Trajectory

    per = trajectory.ticks_per_segment
    segments = min(trajectory.segments, -(-ticks // per))
    return Trajectory(q=trajectory.q[:segments + 1], qd=trajectory.qd[:segments + 1],
                      setpoint_period=trajectory.setpoint_period, tick=trajectory.tick,
                      start_time=trajectory.start_time, name=trajectory.name)
