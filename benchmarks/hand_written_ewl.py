"""A hand-written numba RK4 of the Euclid Web Line unwind section (adhesion), every
state a scalar: the physical reference for the engine's speed (benchmarks/bench_engine.py).

Written by hand for this one topology from the paper's equations ({3}-{10}; flux form
of physics-notes 7), independently of webline's kernel and its generator: unwind 1 with
a dancer-trim speed loop and a wound radius, idlers 2, 3, 5-9 and dancer 4's roller with
Coulomb bearings (per-step stiction, the paper's method), dancer 4's arm, lead 10 with a
speed PI loop, nine spans (two of them lengthened by the dancer). Parameters are read
from webline's compiled arrays once, before the loop (so both run the same line); the
loop then touches no arrays except to save a sample every ``save_every`` steps.

State order (webline's, compile_line): 0 unwind omega, 1 unwind radius, 2 its speed-loop
integrator, 3 its trim integrator, 4-5 idlers 2-3, 6 dancer roller, 7 arm angle,
8 arm rate, 9-13 idlers 5-9, 14 lead omega, 15 its integrator, 16-24 span tensions,
25-26 web paid out and taken up.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from webline.kernel import layout as K
from webline.kernel.profile import profile_speed_accel

#: idler-like rollers (Coulomb bearing), their roller and omega-state indices
IDLERS = ((1, 4), (2, 5), (3, 6), (4, 9), (5, 10), (6, 11), (7, 12), (8, 13))


@numba.njit(cache=True, error_model="numpy")
def friction_mode(omega, torque, static):
    """+1 / -1 turning (Coulomb friction opposes that sign), 0 held by stiction."""
    if omega > 0.0:
        return 1.0
    if omega < 0.0:
        return -1.0
    if abs(torque) <= static:
        return 0.0
    return 1.0 if torque > 0.0 else -1.0


@numba.njit(cache=True, error_model="numpy")
def run(y0, dt, n_steps, save_every, rp, sp, gp, knot_t, knot_v, out):
    """``n_steps`` RK4 steps from ``y0``; the state every ``save_every`` steps into ``out``."""
    rounding = gp[K.GP_ROUNDING]
    t_entry = gp[K.GP_ENTRY_TENSION]
    t_exit = gp[K.GP_EXIT_TENSION]
    e_wound = gp[K.GP_WOUND_STRAIN]
    e_exit = gp[K.GP_EXIT_STRAIN]
    # spans
    ea0, ea1, ea2, ea3, ea4, ea5, ea6, ea7, ea8 = (sp[0, K.SP_EA], sp[1, K.SP_EA], sp[2, K.SP_EA], sp[3, K.SP_EA],
                                                   sp[4, K.SP_EA], sp[5, K.SP_EA], sp[6, K.SP_EA], sp[7, K.SP_EA],
                                                   sp[8, K.SP_EA])
    c0, c1, c2, c3, c4, c5, c6, c7, c8 = (sp[0, K.SP_INV_EA], sp[1, K.SP_INV_EA], sp[2, K.SP_INV_EA],
                                          sp[3, K.SP_INV_EA], sp[4, K.SP_INV_EA], sp[5, K.SP_INV_EA],
                                          sp[6, K.SP_INV_EA], sp[7, K.SP_INV_EA], sp[8, K.SP_INV_EA])
    il0, il1, il4, il5, il6, il7, il8 = (sp[0, K.SP_INV_LENGTH], sp[1, K.SP_INV_LENGTH], sp[4, K.SP_INV_LENGTH],
                                         sp[5, K.SP_INV_LENGTH], sp[6, K.SP_INV_LENGTH], sp[7, K.SP_INV_LENGTH],
                                         sp[8, K.SP_INV_LENGTH])
    len2, len3 = sp[2, K.SP_LENGTH], sp[3, K.SP_LENGTH]
    # idlers and the dancer roller: radius, viscous drag, 1/J, Coulomb and static torque
    r1, r2, r3, r4, r5, r6, r7, r8 = (rp[1, K.RP_RADIUS], rp[2, K.RP_RADIUS], rp[3, K.RP_RADIUS], rp[4, K.RP_RADIUS],
                                      rp[5, K.RP_RADIUS], rp[6, K.RP_RADIUS], rp[7, K.RP_RADIUS], rp[8, K.RP_RADIUS])
    b1, b2, b3, b4, b5, b6, b7, b8 = (rp[1, K.RP_VISCOUS], rp[2, K.RP_VISCOUS], rp[3, K.RP_VISCOUS],
                                      rp[4, K.RP_VISCOUS], rp[5, K.RP_VISCOUS], rp[6, K.RP_VISCOUS],
                                      rp[7, K.RP_VISCOUS], rp[8, K.RP_VISCOUS])
    j1, j2, j3, j4, j5, j6, j7, j8 = (rp[1, K.RP_INV_INERTIA], rp[2, K.RP_INV_INERTIA], rp[3, K.RP_INV_INERTIA],
                                      rp[4, K.RP_INV_INERTIA], rp[5, K.RP_INV_INERTIA], rp[6, K.RP_INV_INERTIA],
                                      rp[7, K.RP_INV_INERTIA], rp[8, K.RP_INV_INERTIA])
    f1, f2, f3, f4, f5, f6, f7, f8 = (rp[1, K.RP_COULOMB], rp[2, K.RP_COULOMB], rp[3, K.RP_COULOMB],
                                      rp[4, K.RP_COULOMB], rp[5, K.RP_COULOMB], rp[6, K.RP_COULOMB],
                                      rp[7, K.RP_COULOMB], rp[8, K.RP_COULOMB])
    s1, s2, s3, s4, s5, s6, s7, s8 = (rp[1, K.RP_STATIC], rp[2, K.RP_STATIC], rp[3, K.RP_STATIC], rp[4, K.RP_STATIC],
                                      rp[5, K.RP_STATIC], rp[6, K.RP_STATIC], rp[7, K.RP_STATIC], rp[8, K.RP_STATIC])
    # dancer 4's arm
    damping, spring, loading = rp[3, K.RP_PIVOT_DAMPING], rp[3, K.RP_SPRING], rp[3, K.RP_LOADING]
    arm_in, arm_out, gravity, arm_inertia = (rp[3, K.RP_ARM_IN], rp[3, K.RP_ARM_OUT], rp[3, K.RP_GRAVITY],
                                             rp[3, K.RP_ARM_INERTIA])
    # unwind 1: wound roll, speed PI with dancer trim and feedforward
    u_ratio, u_visc, u_coef = rp[0, K.RP_SPEED_RATIO], rp[0, K.RP_VISCOUS], rp[0, K.RP_WOUND_COEF]
    u_inertia, u_core, u_rate = rp[0, K.RP_INERTIA], rp[0, K.RP_CORE_RADIUS], rp[0, K.RP_RADIUS_RATE]
    u_kp, u_ki, u_limit = rp[0, K.RP_KP], rp[0, K.RP_KI], rp[0, K.RP_CURRENT_LIMIT]
    u_kt, u_inv_kt = rp[0, K.RP_TORQUE_PER_AMP], rp[0, K.RP_INV_TORQUE_PER_AMP]
    u_set, u_trim_kp, u_trim_ki = rp[0, K.RP_TRIM_SETPOINT], rp[0, K.RP_TRIM_KP], rp[0, K.RP_TRIM_KI]
    # lead 10: speed PI with feedforward
    l_ratio, l_radius, l_visc, l_inv_j = (rp[9, K.RP_SPEED_RATIO], rp[9, K.RP_RADIUS], rp[9, K.RP_VISCOUS],
                                          rp[9, K.RP_INV_INERTIA])
    l_kp, l_ki, l_limit = rp[9, K.RP_KP], rp[9, K.RP_KI], rp[9, K.RP_CURRENT_LIMIT]
    l_kt, l_inv_kt = rp[9, K.RP_TORQUE_PER_AMP], rp[9, K.RP_INV_TORQUE_PER_AMP]

    def pi_loop(kp, ki, limit, error, integral, feedforward):
        command = kp * error + integral + feedforward
        if command > limit:
            return limit, ki * error if error < 0.0 else 0.0
        if command < -limit:
            return -limit, ki * error if error > 0.0 else 0.0
        return command, ki * error

    def rhs(t, v, a, state, modes):
        # the states and modes arrive as tuples of scalars (a closure takes at most 30
        # arguments in numba); unpacked, each is a scalar again
        (x0, x1, x2, x3, x4, x5, x6, x7, x8, x9, x10, x11, x12, x13,
         x14, x15, x16, x17, x18, x19, x20, x21, x22, x23, x24, x25, x26) = state
        m1, m2, m3, m4, m5, m6, m7, m8 = modes
        # strains; spans 2 and 3 are lengthened by the dancer arm (paper {9}, {10})
        sin_g = math.sin(x7)
        cos_g = math.cos(x7)
        e0, e1, e2, e3, e4, e5, e6, e7, e8 = (x16 * c0, x17 * c1, x18 * c2, x19 * c3, x20 * c4, x21 * c5,
                                              x22 * c6, x23 * c7, x24 * c8)
        length2 = len2 + arm_in * sin_g
        length3 = len3 + arm_out * sin_g
        rate2 = arm_in * cos_g * x8
        rate3 = arm_out * cos_g * x8
        # surface speeds and the web flux over each roller, upwind (physics-notes 7, 9)
        vs0 = x1 * x0
        vs1, vs2, vs3, vs4 = r1 * x4, r2 * x5, r3 * x6, r4 * x9
        vs5, vs6, vs7, vs8 = r5 * x10, r6 * x11, r7 * x12, r8 * x13
        vs9 = l_radius * x14
        q0 = vs0 * (1.0 - (e_wound if vs0 >= 0.0 else e0))
        q1 = vs1 * (1.0 - (e0 if vs1 >= 0.0 else e1))
        q2 = vs2 * (1.0 - (e1 if vs2 >= 0.0 else e2))
        q3 = vs3 * (1.0 - (e2 if vs3 >= 0.0 else e3))
        q4 = vs4 * (1.0 - (e3 if vs4 >= 0.0 else e4))
        q5 = vs5 * (1.0 - (e4 if vs5 >= 0.0 else e5))
        q6 = vs6 * (1.0 - (e5 if vs6 >= 0.0 else e6))
        q7 = vs7 * (1.0 - (e6 if vs7 >= 0.0 else e7))
        q8 = vs8 * (1.0 - (e7 if vs8 >= 0.0 else e8))
        q9 = vs9 * (1.0 - (e8 if vs9 >= 0.0 else e_exit))
        # span tensions, paper {5}, {9}, {10}
        d16 = ea0 * (q1 - q0) * il0
        d17 = ea1 * (q2 - q1) * il1
        d18 = ea2 * (q3 - q2 + (1.0 - e2) * rate2) / length2
        d19 = ea3 * (q4 - q3 + (1.0 - e3) * rate3) / length3
        d20 = ea4 * (q5 - q4) * il4
        d21 = ea5 * (q6 - q5) * il5
        d22 = ea6 * (q7 - q6) * il6
        d23 = ea7 * (q8 - q7) * il7
        d24 = ea8 * (q9 - q8) * il8
        # idlers and the dancer roller: web torque, drag, Coulomb friction unless held
        tq1 = r1 * (x17 - x16) - b1 * x4
        tq2 = r2 * (x18 - x17) - b2 * x5
        tq3 = r3 * (x19 - x18) - b3 * x6
        tq4 = r4 * (x20 - x19) - b4 * x9
        tq5 = r5 * (x21 - x20) - b5 * x10
        tq6 = r6 * (x22 - x21) - b6 * x11
        tq7 = r7 * (x23 - x22) - b7 * x12
        tq8 = r8 * (x24 - x23) - b8 * x13
        d4 = (tq1 - f1 * m1) * j1 if m1 != 0.0 else 0.0
        d5 = (tq2 - f2 * m2) * j2 if m2 != 0.0 else 0.0
        d6 = (tq3 - f3 * m3) * j3 if m3 != 0.0 else 0.0
        d9 = (tq4 - f4 * m4) * j4 if m4 != 0.0 else 0.0
        d10 = (tq5 - f5 * m5) * j5 if m5 != 0.0 else 0.0
        d11 = (tq6 - f6 * m6) * j6 if m6 != 0.0 else 0.0
        d12 = (tq7 - f7 * m7) * j7 if m7 != 0.0 else 0.0
        d13 = (tq8 - f8 * m8) * j8 if m8 != 0.0 else 0.0
        # dancer arm, paper {8}
        d7 = x8
        d8 = (-damping * x8 - spring * x7 + loading - (x18 * arm_in + x19 * arm_out) * cos_g
              + gravity * sin_g) / arm_inertia
        # unwind: J(R) of the wound roll, trimmed speed reference, PI with feedforward
        r2_, c2_ = x1 * x1, u_core * u_core
        u_inv_j = 1.0 / (u_inertia + u_coef * (r2_ * r2_ - c2_ * c2_))
        angle_error = u_set - x7
        reference = u_ratio * v + (u_trim_kp * angle_error + x3)
        d3 = u_trim_ki * angle_error
        feedforward = u_ratio * a / (x1 * u_inv_j) * u_inv_kt
        current, d2 = pi_loop(u_kp, u_ki, u_limit, reference - vs0, x2, feedforward)
        d0 = (x1 * (x16 - t_entry) - u_visc * x0 + u_kt * current) * u_inv_j
        d1 = -u_rate * x0
        # lead: PI with feedforward
        feedforward = l_ratio * a / (l_radius * l_inv_j) * l_inv_kt
        current, d15 = pi_loop(l_kp, l_ki, l_limit, l_ratio * v - vs9, x15, feedforward)
        d14 = (l_radius * (t_exit - x24) - l_visc * x14 + l_kt * current) * l_inv_j
        return (d0, d1, d2, d3, d4, d5, d6, d7, d8, d9, d10, d11, d12, d13, d14, d15, d16, d17, d18, d19, d20, d21,
            d22, d23, d24, q0, q9), (tq1, tq2, tq3, tq4, tq5, tq6, tq7, tq8)

    (x0, x1, x2, x3, x4, x5, x6, x7, x8, x9, x10, x11, x12, x13,
     x14, x15, x16, x17, x18, x19, x20, x21, x22, x23, x24, x25, x26) = (
        y0[0], y0[1], y0[2], y0[3], y0[4], y0[5], y0[6], y0[7], y0[8], y0[9], y0[10], y0[11], y0[12], y0[13],
        y0[14], y0[15], y0[16], y0[17], y0[18], y0[19], y0[20], y0[21], y0[22], y0[23], y0[24], y0[25], y0[26])
    m1, m2, m3, m4, m5, m6, m7, m8 = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    half = 0.5 * dt
    sixth = dt / 6.0
    row = 0
    v0, a0 = profile_speed_accel(0.0, knot_t, knot_v, rounding)
    for n in range(n_steps + 1):
        t = n * dt
        (k1_0, k1_1, k1_2, k1_3, k1_4, k1_5, k1_6, k1_7, k1_8, k1_9, k1_10, k1_11, k1_12, k1_13, k1_14, k1_15,
            k1_16, k1_17, k1_18, k1_19, k1_20, k1_21, k1_22, k1_23, k1_24, k1_25, k1_26), tq = rhs(t, v0, a0, (x0,
            x1, x2, x3, x4, x5, x6, x7, x8, x9, x10, x11, x12, x13, x14, x15, x16, x17, x18, x19, x20, x21, x22,
            x23, x24, x25, x26), (m1, m2, m3, m4, m5, m6, m7, m8))
        # stiction and the Coulomb sign for the step, decided at its start (the paper's method)
        n1, n2, n3, n4 = (friction_mode(x4, tq[0], s1), friction_mode(x5, tq[1], s2),
                          friction_mode(x6, tq[2], s3), friction_mode(x9, tq[3], s4))
        n5, n6, n7, n8 = (friction_mode(x10, tq[4], s5), friction_mode(x11, tq[5], s6),
                          friction_mode(x12, tq[6], s7), friction_mode(x13, tq[7], s8))
        if (n1 != m1 or n2 != m2 or n3 != m3 or n4 != m4 or n5 != m5 or n6 != m6 or n7 != m7 or n8 != m8):
            m1, m2, m3, m4, m5, m6, m7, m8 = n1, n2, n3, n4, n5, n6, n7, n8
            (k1_0, k1_1, k1_2, k1_3, k1_4, k1_5, k1_6, k1_7, k1_8, k1_9, k1_10, k1_11, k1_12, k1_13, k1_14, k1_15,
                k1_16, k1_17, k1_18, k1_19, k1_20, k1_21, k1_22, k1_23, k1_24, k1_25, k1_26), tq = rhs(t, v0, a0,
                (x0, x1, x2, x3, x4, x5, x6, x7, x8, x9, x10, x11, x12, x13, x14, x15, x16, x17, x18, x19, x20, x21,
                x22, x23, x24, x25, x26), (m1, m2, m3, m4, m5, m6, m7, m8))
        if n % save_every == 0:
            out[row, 0] = x0
            out[row, 1] = x1
            out[row, 2] = x2
            out[row, 3] = x3
            out[row, 4] = x4
            out[row, 5] = x5
            out[row, 6] = x6
            out[row, 7] = x7
            out[row, 8] = x8
            out[row, 9] = x9
            out[row, 10] = x10
            out[row, 11] = x11
            out[row, 12] = x12
            out[row, 13] = x13
            out[row, 14] = x14
            out[row, 15] = x15
            out[row, 16] = x16
            out[row, 17] = x17
            out[row, 18] = x18
            out[row, 19] = x19
            out[row, 20] = x20
            out[row, 21] = x21
            out[row, 22] = x22
            out[row, 23] = x23
            out[row, 24] = x24
            out[row, 25] = x25
            out[row, 26] = x26
            row += 1
        if n < n_steps:
            t_next = (n + 1) * dt
            v_half, a_half = profile_speed_accel(t + half, knot_t, knot_v, rounding)
            v0, a0 = profile_speed_accel(t_next, knot_t, knot_v, rounding)
            z0 = x0 + half * k1_0
            z1 = x1 + half * k1_1
            z2 = x2 + half * k1_2
            z3 = x3 + half * k1_3
            z4 = x4 + half * k1_4
            z5 = x5 + half * k1_5
            z6 = x6 + half * k1_6
            z7 = x7 + half * k1_7
            z8 = x8 + half * k1_8
            z9 = x9 + half * k1_9
            z10 = x10 + half * k1_10
            z11 = x11 + half * k1_11
            z12 = x12 + half * k1_12
            z13 = x13 + half * k1_13
            z14 = x14 + half * k1_14
            z15 = x15 + half * k1_15
            z16 = x16 + half * k1_16
            z17 = x17 + half * k1_17
            z18 = x18 + half * k1_18
            z19 = x19 + half * k1_19
            z20 = x20 + half * k1_20
            z21 = x21 + half * k1_21
            z22 = x22 + half * k1_22
            z23 = x23 + half * k1_23
            z24 = x24 + half * k1_24
            z25 = x25 + half * k1_25
            z26 = x26 + half * k1_26
            (k2_0, k2_1, k2_2, k2_3, k2_4, k2_5, k2_6, k2_7, k2_8, k2_9, k2_10, k2_11, k2_12, k2_13, k2_14, k2_15,
                k2_16, k2_17, k2_18, k2_19, k2_20, k2_21, k2_22, k2_23, k2_24, k2_25, k2_26), _ = rhs(t + half,
                v_half, a_half, (z0, z1, z2, z3, z4, z5, z6, z7, z8, z9, z10, z11, z12, z13, z14, z15, z16, z17,
                z18, z19, z20, z21, z22, z23, z24, z25, z26), (m1, m2, m3, m4, m5, m6, m7, m8))
            z0 = x0 + half * k2_0
            z1 = x1 + half * k2_1
            z2 = x2 + half * k2_2
            z3 = x3 + half * k2_3
            z4 = x4 + half * k2_4
            z5 = x5 + half * k2_5
            z6 = x6 + half * k2_6
            z7 = x7 + half * k2_7
            z8 = x8 + half * k2_8
            z9 = x9 + half * k2_9
            z10 = x10 + half * k2_10
            z11 = x11 + half * k2_11
            z12 = x12 + half * k2_12
            z13 = x13 + half * k2_13
            z14 = x14 + half * k2_14
            z15 = x15 + half * k2_15
            z16 = x16 + half * k2_16
            z17 = x17 + half * k2_17
            z18 = x18 + half * k2_18
            z19 = x19 + half * k2_19
            z20 = x20 + half * k2_20
            z21 = x21 + half * k2_21
            z22 = x22 + half * k2_22
            z23 = x23 + half * k2_23
            z24 = x24 + half * k2_24
            z25 = x25 + half * k2_25
            z26 = x26 + half * k2_26
            (k3_0, k3_1, k3_2, k3_3, k3_4, k3_5, k3_6, k3_7, k3_8, k3_9, k3_10, k3_11, k3_12, k3_13, k3_14, k3_15,
                k3_16, k3_17, k3_18, k3_19, k3_20, k3_21, k3_22, k3_23, k3_24, k3_25, k3_26), _ = rhs(t + half,
                v_half, a_half, (z0, z1, z2, z3, z4, z5, z6, z7, z8, z9, z10, z11, z12, z13, z14, z15, z16, z17,
                z18, z19, z20, z21, z22, z23, z24, z25, z26), (m1, m2, m3, m4, m5, m6, m7, m8))
            z0 = x0 + dt * k3_0
            z1 = x1 + dt * k3_1
            z2 = x2 + dt * k3_2
            z3 = x3 + dt * k3_3
            z4 = x4 + dt * k3_4
            z5 = x5 + dt * k3_5
            z6 = x6 + dt * k3_6
            z7 = x7 + dt * k3_7
            z8 = x8 + dt * k3_8
            z9 = x9 + dt * k3_9
            z10 = x10 + dt * k3_10
            z11 = x11 + dt * k3_11
            z12 = x12 + dt * k3_12
            z13 = x13 + dt * k3_13
            z14 = x14 + dt * k3_14
            z15 = x15 + dt * k3_15
            z16 = x16 + dt * k3_16
            z17 = x17 + dt * k3_17
            z18 = x18 + dt * k3_18
            z19 = x19 + dt * k3_19
            z20 = x20 + dt * k3_20
            z21 = x21 + dt * k3_21
            z22 = x22 + dt * k3_22
            z23 = x23 + dt * k3_23
            z24 = x24 + dt * k3_24
            z25 = x25 + dt * k3_25
            z26 = x26 + dt * k3_26
            (k4_0, k4_1, k4_2, k4_3, k4_4, k4_5, k4_6, k4_7, k4_8, k4_9, k4_10, k4_11, k4_12, k4_13, k4_14, k4_15,
                k4_16, k4_17, k4_18, k4_19, k4_20, k4_21, k4_22, k4_23, k4_24, k4_25, k4_26), _ = rhs(t_next, v0,
                a0, (z0, z1, z2, z3, z4, z5, z6, z7, z8, z9, z10, z11, z12, z13, z14, z15, z16, z17, z18, z19, z20,
                z21, z22, z23, z24, z25, z26), (m1, m2, m3, m4, m5, m6, m7, m8))
            x0 += sixth * (k1_0 + 2.0 * (k2_0 + k3_0) + k4_0)
            x1 += sixth * (k1_1 + 2.0 * (k2_1 + k3_1) + k4_1)
            x2 += sixth * (k1_2 + 2.0 * (k2_2 + k3_2) + k4_2)
            x3 += sixth * (k1_3 + 2.0 * (k2_3 + k3_3) + k4_3)
            x4 += sixth * (k1_4 + 2.0 * (k2_4 + k3_4) + k4_4)
            x5 += sixth * (k1_5 + 2.0 * (k2_5 + k3_5) + k4_5)
            x6 += sixth * (k1_6 + 2.0 * (k2_6 + k3_6) + k4_6)
            x7 += sixth * (k1_7 + 2.0 * (k2_7 + k3_7) + k4_7)
            x8 += sixth * (k1_8 + 2.0 * (k2_8 + k3_8) + k4_8)
            x9 += sixth * (k1_9 + 2.0 * (k2_9 + k3_9) + k4_9)
            x10 += sixth * (k1_10 + 2.0 * (k2_10 + k3_10) + k4_10)
            x11 += sixth * (k1_11 + 2.0 * (k2_11 + k3_11) + k4_11)
            x12 += sixth * (k1_12 + 2.0 * (k2_12 + k3_12) + k4_12)
            x13 += sixth * (k1_13 + 2.0 * (k2_13 + k3_13) + k4_13)
            x14 += sixth * (k1_14 + 2.0 * (k2_14 + k3_14) + k4_14)
            x15 += sixth * (k1_15 + 2.0 * (k2_15 + k3_15) + k4_15)
            x16 += sixth * (k1_16 + 2.0 * (k2_16 + k3_16) + k4_16)
            x17 += sixth * (k1_17 + 2.0 * (k2_17 + k3_17) + k4_17)
            x18 += sixth * (k1_18 + 2.0 * (k2_18 + k3_18) + k4_18)
            x19 += sixth * (k1_19 + 2.0 * (k2_19 + k3_19) + k4_19)
            x20 += sixth * (k1_20 + 2.0 * (k2_20 + k3_20) + k4_20)
            x21 += sixth * (k1_21 + 2.0 * (k2_21 + k3_21) + k4_21)
            x22 += sixth * (k1_22 + 2.0 * (k2_22 + k3_22) + k4_22)
            x23 += sixth * (k1_23 + 2.0 * (k2_23 + k3_23) + k4_23)
            x24 += sixth * (k1_24 + 2.0 * (k2_24 + k3_24) + k4_24)
            x25 += sixth * (k1_25 + 2.0 * (k2_25 + k3_25) + k4_25)
            x26 += sixth * (k1_26 + 2.0 * (k2_26 + k3_26) + k4_26)
            # a roller whose speed crossed zero against its friction stops there
            x4 = 0.0 if x4 * m1 < 0.0 else x4
            x5 = 0.0 if x5 * m2 < 0.0 else x5
            x6 = 0.0 if x6 * m3 < 0.0 else x6
            x9 = 0.0 if x9 * m4 < 0.0 else x9
            x10 = 0.0 if x10 * m5 < 0.0 else x10
            x11 = 0.0 if x11 * m6 < 0.0 else x11
            x12 = 0.0 if x12 * m7 < 0.0 else x12
            x13 = 0.0 if x13 * m8 < 0.0 else x13
    return row


def hand_written_run(compiled, dt, n_steps, save_every):
    """Run the hand-written kernel on ``compiled``'s parameters; (saved states, rows)."""
    out = np.zeros((n_steps // save_every + 1, 27))
    rows = run(compiled.y0, dt, n_steps, save_every, compiled.rp, compiled.sp, compiled.gp,
               compiled.knot_t, compiled.knot_v, out)
    return out[:rows]
