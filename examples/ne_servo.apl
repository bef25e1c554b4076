# The servo loop of the PUMA 560 on the APAC: interpolation between the host's set points,
# sin and cos of the measured joint angles, and computed-torque control (docs/servo.md).
#
# In the paper (Lee, Mudge and Turney, "Special Purpose Processor Architecture", 1981) the
# APAC "performs realtime interpolation between set points from the host machine" and
# "replaces all the functions of the 6503 microprocessors": every set point (28 ms) the
# host sends the segment's motion; every servo tick (1 ms) the chip reads the encoders,
# steps the interpolation, and computes the torques of the control law (Eq. 13) through the
# recursive Newton-Euler equations (Eqs. 3-9) -- examples/ne_dynamics.apl with everything
# the host used to supply computed on the chip.
#
#   every set point:  read the 24 cubic coefficients; set up the difference tables
#   every tick:       read q[i], qd[i]; c[i], s[i] = chip_cos, chip_sin (q[i]);
#                     q_d, qd_d, qdd_d from the tables; tau = N-E with qdd of Eq. 13;
#                     write tau[i]; advance the tables (adds only)
#
# Standard Denavit-Hartenberg frames, all joints rotary; every vector of link i is
# expressed in frame i.

# ---- The PUMA 560: standard DH, no friction, no motor inertia -----------------------

const alpha[1..6] = (pi/2, 0, -pi/2, pi/2, -pi/2, 0)     # link twist (rad)
const a[1..6] = (0, 0.4318, 0.0203, 0, 0, 0)            # link length (m)
const d[1..6] = (0.67183, 0, 0.15005, 0.4318, 0, 0)     # link offset (m)
const m[1..6] = (0, 17.4, 4.8, 0.82, 0.34, 0.09)        # link mass (kg)

# rbar[i]: centre of mass of link i in frame i (m)
const rbar[1..6] = (vec3(0, 0, 0),
                    vec3(-0.3638, 0.006, 0.2275),
                    vec3(-0.0203, -0.0141, 0.070),
                    vec3(0, 0.019, 0),
                    vec3(0, 0, 0),
                    vec3(0, 0, 0.032))

# I[i]: inertia of link i about its centre of mass, in frame i (kg m^2)
const I[1..6] = (diag(0, 0.35, 0),
                 diag(0.13, 0.524, 0.539),
                 diag(0.066, 0.086, 0.0125),
                 diag(1.8e-3, 1.3e-3, 1.8e-3),
                 diag(0.3e-3, 0.4e-3, 0.3e-3),
                 diag(0.15e-3, 0.15e-3, 0.04e-3))

const g = 9.81              # gravity (m/s^2), entering as an upward base acceleration

# ---- The servo: timing and gains ----------------------------------------------------

const ticks = 28            # servo ticks per set point (28 ms / 1 ms)
const h = 0.001             # servo tick (s)
const Kp = 100              # Eq. 13 position gain (1/s^2)
const Kv = 2*sqrt(Kp)       # velocity gain (1/s): critically damped

# ---- The difference tables of the desired motion (docs/servo.md, "Interpolation") ----
#
# Per joint, the cubic q(n) = a0 + a1 n + a2 n^2 + a3 n^3 in ticks n, as forward
# differences at a step of one tick: three chains, each entry advanced by the next.

state qt[1..6] = 0          # q_d and its differences
state dq[1..6] = 0
state d2q[1..6] = 0
state d3q[1..6] = 0
state vt[1..6] = 0          # qd_d (rad/s) and its differences
state dv[1..6] = 0
state d2v[1..6] = 0
state at[1..6] = 0          # qdd_d (rad/s^2) and its difference
state dat[1..6] = 0

# A_i = Rz(q_i) Rx(alpha_i), the rotation from frame i to frame i-1: the paper's
# R_i^{i-1} is transpose(A[i]) and its R_i^{i+1} is A[i+1].
def dh(c, s, alpha) = mat3(c, -cos(alpha)*s,  sin(alpha)*s,
                           s,  cos(alpha)*c, -sin(alpha)*c,
                           0,  sin(alpha),    cos(alpha))

every setpoint:
    # What the host sends: the segment's cubic, 4 words a joint (docs/servo.md)
    input a0[1..6], a1[1..6], a2[1..6], a3[1..6]

    for i in 1..6:
        qt[i] := a0[i]
        dq[i] := a1[i] + a2[i] + a3[i]
        d2q[i] := 2*a2[i] + 6*a3[i]
        d3q[i] := 6*a3[i]
        vt[i] := a1[i]/h
        dv[i] := (2*a2[i] + 3*a3[i])/h
        d2v[i] := 6*a3[i]/h
        at[i] := 2*a2[i]/(h*h)
        dat[i] := 6*a3[i]/(h*h)

    repeat ticks:
        input q[1..6], qd[1..6]             # the encoders: joint angles (rad), rates (rad/s)
        output tau[1..6]                    # joint torques (N m)

        scalar c[1..6], s[1..6]             # cos q[i], sin q[i], on the chip
        scalar qdd[1..6]                    # joint accelerations the control law asks for
        mat3 A[1..7]
        vec3 r[1..6]                # the paper's r_i: origin of frame i from frame i-1
        vec3 w[0..6], wd[0..6]      # angular velocity and acceleration of link i
        vec3 acc[0..6]              # linear acceleration of the origin of frame i
        vec3 accbar[1..6]           # linear acceleration of the centre of mass
        vec3 F[1..6]                # total force on link i
        vec3 f[1..7], n[1..7]       # force and moment exerted on link i by link i-1

        # ---- Forward recursion, base to hand (Eqs. 3-6) -----------------------------

        w[0] = vec3(0, 0, 0)
        wd[0] = vec3(0, 0, 0)
        acc[0] = vec3(0, 0, g)      # gravity as a base acceleration

        for i in 1..6:
            c[i] = chip_cos(q[i])
            s[i] = chip_sin(q[i])
            qdd[i] = at[i] + Kv*(vt[i] - qd[i]) + Kp*(qt[i] - q[i])                  @eq13
            A[i] = dh(c[i], s[i], alpha[i])
            r[i] = vec3(a[i], d[i]*sin(alpha[i]), d[i]*cos(alpha[i]))
            w[i] = A[i]'*(w[i-1] + qd[i]*z)                                          @eq3
            wd[i] = A[i]'*(wd[i-1] + cross(w[i-1], qd[i]*z) + qdd[i]*z)              @eq4
            acc[i] = (cross(w[i], cross(w[i], r[i])) + cross(wd[i], r[i])
                      + A[i]'*acc[i-1])                                              @eq5
            accbar[i] = (cross(w[i], cross(w[i], rbar[i])) + cross(wd[i], rbar[i])
                         + acc[i])                                                   @eq6
            F[i] = m[i]*accbar[i]                                                    @eq7

        # ---- Backward recursion, hand to base (Eqs. 7-9) ----------------------------

        A[7] = diag(1, 1, 1)        # no link 7: nothing is exerted on the hand
        f[7] = vec3(0, 0, 0)
        n[7] = vec3(0, 0, 0)

        for i in 6..1:
            Af = A[i+1]*f[i+1]                                                       @eq7
            f[i] = F[i] + Af                                                         @eq7
            n[i] = (I[i]*wd[i] + cross(w[i], I[i]*w[i]) + cross(r[i] + rbar[i], F[i])
                    + cross(r[i], Af) + A[i+1]*n[i+1])                               @eq8
            tau[i] = dot(A[i]'*z, n[i])                                              @eq9

        # ---- Advance the difference tables one tick (adds only) ---------------------

        for i in 1..6:
            qt[i] := qt[i] + dq[i]
            dq[i] := dq[i] + d2q[i]
            d2q[i] := d2q[i] + d3q[i]
            vt[i] := vt[i] + dv[i]
            dv[i] := dv[i] + d2v[i]
            at[i] := at[i] + dat[i]
