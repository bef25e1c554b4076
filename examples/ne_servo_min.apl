# A small servo program: the shape of the PUMA servo loop (docs/servo.md) on a two-link
# planar arm, small enough to read in one sitting and to check on the simulator.
#
# Every set point the host sends, per joint, the cubic q(n) = a + b n + c n^2 + d n^3 of
# the segment in ticks n (apacc/servo/trajectory.py); the chip turns it into difference
# tables kept in state registers and advances them by forward differencing, adds only,
# at every tick (apacc/servo/interpolation.py).  Every tick the encoders give q and qd,
# the chip computes cos and sin of q itself (apacc/servo/sincos.py), and the control law
# of Eq. 13 with integral action and gravity compensation gives the torques.

const ticks = 4                     # servo ticks per set point
const h = 0.001                     # tick (s)
const Kp = 100                      # position gain (1/s^2)
const Kv = 2*sqrt(Kp)               # velocity gain (1/s): critically damped
const Ki = 50                       # integral gain (1/s^3)
const g = 9.81                      # gravity (m/s^2)

# The arm: link masses (kg), lengths (m), centres of mass (m), inertias about the joints
const m[1..2] = (2.0, 1.2)
const l[1..2] = (0.5, 0.4)
const lc[1..2] = (0.25, 0.2)
const J[1..2] = (0.35, 0.06)

# Difference tables of the desired motion, one set per joint (docs/servo.md, "Interpolation")
state qt[1..2] = 0                  # q_d and its differences
state dq[1..2] = 0
state d2q[1..2] = 0
state d3q[1..2] = 0
state vt[1..2] = 0                  # qd_d and its differences
state dv[1..2] = 0
state d2v[1..2] = 0
state at[1..2] = 0                  # qdd_d and its difference
state dat[1..2] = 0
state ie[1..2] = 0                  # integral of the position error (rad s)

every setpoint:
    input a[1..2], b[1..2], c[1..2], d[1..2]        # the segment's cubic, per joint
    for i in 1..2:
        qt[i] := a[i]
        dq[i] := b[i] + c[i] + d[i]
        d2q[i] := 2*c[i] + 6*d[i]
        d3q[i] := 6*d[i]
        vt[i] := b[i]/h
        dv[i] := (2*c[i] + 3*d[i])/h
        d2v[i] := 6*d[i]/h
        at[i] := 2*c[i]/(h*h)
        dat[i] := 6*d[i]/(h*h)

    repeat ticks:
        input q[1..2], qd[1..2]                     # the encoders, every tick
        output tau[1..2]

        c1 = chip_cos(q[1])
        s1 = chip_sin(q[1])
        c2 = chip_cos(q[2])
        s2 = chip_sin(q[2])
        c12 = c1*c2 - s1*s2                         # cos(q1 + q2)
        scalar G[1..2]                              # gravity torques
        G[2] = m[2]*lc[2]*g*c12
        G[1] = (m[1]*lc[1] + m[2]*l[1])*g*c1 + G[2]

        for i in 1..2:
            e = qt[i] - q[i]
            qdd = at[i] + Kv*(vt[i] - qd[i]) + Kp*e + Ki*ie[i]      @eq13
            ie[i] := ie[i] + h*e
            qt[i] := qt[i] + dq[i]                  # advance the tables one tick
            dq[i] := dq[i] + d2q[i]
            d2q[i] := d2q[i] + d3q[i]
            vt[i] := vt[i] + dv[i]
            dv[i] := dv[i] + d2v[i]
            at[i] := at[i] + dat[i]
            tau[i] = J[i]*qdd + G[i]
