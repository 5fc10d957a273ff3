"""A fixed-step RK4 kernel generated for one line topology (adhesion and stick/slip runs).

Why it exists: the general kernel (:func:`webline.kernel.integrate.integrate_rk4_general`)
passes every intermediate through small arrays (``ro``, ``so``, ``k1`` ... ``k4``):
hundreds of stores per step, each followed by loads of the same or of other arrays.
Its speed then depends on where those arrays and the code happen to sit in memory
(measured: 0.47 to 0.86 million steps/s for the same machine code; the CPU's
memory-dependence prediction and 4 KiB address aliasing between a store and a later
load are the mechanisms; see docs/performance.md). Here the topology (which roller
is what, which state is where, which span touches a dancer) is written into the
source as constants, every state, stage and intermediate is a local scalar, and the
parameter values are read from the arrays once, before the time loop. The step loop
then touches no arrays at all except at save points: its speed no longer depends on
placement, and it does less work.

Bit-identical to the general kernel: every floating-point expression below is the
general kernel's (:mod:`webline.kernel.rhs`, :mod:`webline.kernel.integrate`) with
the same operands in the same order; only indexing is resolved at generation time.
Save points, failures and the per-roller outputs are computed by the general code
itself (:func:`webline.kernel.integrate.refresh_outputs`), on the same state.

Scope: lines whose rollers adhere or use the ``stick_slip`` / ``dwivedula_pagilla``
models with constant capstan limits (no air film, no slip-speed dependent COF);
Whitworth, SFDR and regularized rollers, and variable limits, run the general kernel.
Slip lines take a hybrid path. Every step that starts with all slip-capable rollers
sticking and each one's tension ratio inside its static cone (update_stick_slip_modes'
test, the same expressions on the scalar tensions) is the scalar adhesion step: there
the general kernel's equations are adhesion too (slip_fluxes and solve_slip_fluxes
change nothing, sliding-distance and energy rates are 0, the mode update writes
nothing, Whitworth's projection has no roller to act on). Every other step (a roller
slipping, or entering slip) stores the scalars into the general kernel's arrays, runs
the general kernel's own step (:func:`webline.kernel.integrate.general_step`: mode
update, first stage, check, save, four stages, clamp, projection) and loads them back.
The generated module is written to a cache folder (named by a hash
of its source, so layout edits regenerate it) and compiled by numba with
``cache=True`` like every other kernel.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from . import layout as K

#: Bump when the generator's output changes in a way the source hash would not show.
GENERATOR_VERSION = 8

_loaded: dict[str, object] = {}


def _names(prefix: str) -> dict[int, str]:
    return {getattr(K, n): n[len(prefix):] for n in dir(K) if n.startswith(prefix) and not n.startswith("N_")}


_RP = _names("RP_")
_SP = _names("SP_")
_GP = _names("GP_")


class _Source:
    """Lines of generated Python with indentation, and the parameters they read."""

    def __init__(self):
        self.lines: list[str] = []
        self.params: dict[str, str] = {}  # local name -> array expression

    def emit(self, indent: int, text: str):
        self.lines.append("    " * indent + text)

    def rp(self, i: int, col: int) -> str:
        name = f"r{i}_{_RP[col].lower()}"
        self.params[name] = f"rp[{i}, {col}]"
        return name

    def sp(self, k: int, col: int) -> str:
        name = f"s{k}_{_SP[col].lower()}"
        self.params[name] = f"sp[{k}, {col}]"
        return name

    def gp(self, col: int) -> str:
        name = f"g_{_GP[col].lower()}"
        self.params[name] = f"gp[{col}]"
        return name


def specialisable(ri, si, gp, di, n_y) -> bool:
    """True if the generated kernel covers this line: spans between consecutive
    rollers, every state written by one equation, and slip models (if any) only
    ``stick_slip`` and ``dwivedula_pagilla`` with constant capstan limits (no air film,
    no slip-speed dependent COF). Whitworth, SFDR and regularized rollers keep the
    general kernel."""
    n_r, n_s = ri.shape[0], si.shape[0]
    if n_r < 2 or n_s != n_r - 1:
        return False
    models = ri[:, K.RI_SLIP_MODEL]
    if np.any((models != K.SLIP_NONE) & (models != K.SLIP_STICK_SLIP) & (models != K.SLIP_DWIVEDULA_PAGILLA)):
        return False
    if np.any(ri[:, K.RI_WEB_SPEED] >= 0) or np.any(ri[:, K.RI_VARIABLE_COF] != 0):
        return False
    return True


def _slip_rollers(ri, gp) -> list[int]:
    """Rollers whose stick/slip modes update_stick_slip_modes decides (rollers with the
    stick_slip or dwivedula_pagilla model, end rollers included, on a line with slip on)."""
    if gp[K.GP_ANY_SLIP] == 0.0:
        return []
    return [i for i in range(ri.shape[0])
            if ri[i, K.RI_SLIP_MODEL] in (K.SLIP_STICK_SLIP, K.SLIP_DWIVEDULA_PAGILLA)]


def _tensions_around(src: "_Source", i: int, ri, si, y) -> tuple[str, str]:
    """integrate.span_tensions_around as source: the spans' tensions, the section
    boundaries' at the ends."""
    n_s = si.shape[0]
    t_in = y(si[i - 1, K.SI_TENSION]) if i > 0 else src.gp(K.GP_ENTRY_TENSION)
    if i < n_s:
        t_out = y(si[i, K.SI_TENSION])
    elif ri[i, K.RI_KIND] == K.KIND_REWIND:
        t_out = "0.0"
    else:
        t_out = src.gp(K.GP_EXIT_TENSION)
    return t_in, t_out


def topology_key(ri, si, gp, di, n_y) -> tuple:
    """Everything the generated source depends on (not the parameter values)."""
    return (GENERATOR_VERSION, n_y, ri.tobytes(), ri.shape, si.tobytes(), si.shape,
            int(gp[K.GP_INFLOW]), int(gp[K.GP_OUTFLOW]), gp[K.GP_ANY_SLIP] != 0.0, tuple(sorted(set(di[:, K.DI_ROLLER].tolist()))))


def _coulomb_rollers(ri) -> list[int]:
    """Rollers whose friction modes update_friction_modes decides (the others keep
    stuck = 0, direction = 0 for the whole run)."""
    return [i for i in range(ri.shape[0])
            if ri[i, K.RI_HAS_COULOMB] != 0 and ri[i, K.RI_CONTROL] != K.CTRL_IDEAL]


def _emit_rhs(src: _Source, ind: int, ri, si, gp, disturbed, y, dy, t, v, a, tag):
    """The body of line_rhs_at for this topology (adhesion): dy[j] named ``dy(j)``.

    ``y(j)`` names state j; friction modes are the scalars ``st{i}`` and ``dr{i}``;
    the net torque excluding Coulomb friction goes to ``tq{i}`` (ro[:, RO_TORQUE]).
    Intermediates carry the suffix ``tag`` so that the copies do not share names.
    """
    e = lambda text: src.emit(ind, text)  # noqa: E731
    n_r, n_s = ri.shape[0], si.shape[0]
    coulomb = set(_coulomb_rollers(ri))
    written = set()

    def put(j, expr):
        written.add(j)
        e(f"{dy(j)} = {expr}")

    # Roller kinematics: radius, surface speed, and a dancer's sin and cos.
    for i in range(n_r):
        k_radius = ri[i, K.RI_RADIUS]
        e(f"R{i}{tag} = {y(k_radius) if k_radius >= 0 else src.rp(i, K.RP_RADIUS)}")
        if ri[i, K.RI_CONTROL] == K.CTRL_IDEAL:
            e(f"V{i}{tag} = {src.rp(i, K.RP_SPEED_RATIO)} * {v}")
        else:
            e(f"V{i}{tag} = R{i}{tag} * {y(ri[i, K.RI_OMEGA])}")
        if ri[i, K.RI_KIND] == K.KIND_DANCER:
            e(f"SG{i}{tag} = math.sin({y(ri[i, K.RI_GAMMA])})")
            e(f"CG{i}{tag} = math.cos({y(ri[i, K.RI_GAMMA])})")

    # Span strains, lengths and length rates (paper {9}, {10}; physics-notes 2).
    for k in range(n_s):
        e(f"E{k}{tag} = {y(si[k, K.SI_TENSION])} * {src.sp(k, K.SP_INV_EA)}")
        up, down = si[k, K.SI_DANCER_UP], si[k, K.SI_DANCER_DOWN]
        length, rate = src.sp(k, K.SP_LENGTH), "0.0"
        if up >= 0:
            length = f"({length} + {src.rp(up, K.RP_ARM_OUT)} * SG{up}{tag})"
            rate = f"({rate} + {src.rp(up, K.RP_ARM_OUT)} * CG{up}{tag} * {y(ri[up, K.RI_GAMMA_RATE])})"
        if down >= 0:
            length = f"({length} + {src.rp(down, K.RP_ARM_IN)} * SG{down}{tag})"
            rate = f"({rate} + {src.rp(down, K.RP_ARM_IN)} * CG{down}{tag} * {y(ri[down, K.RI_GAMMA_RATE])})"
        if up >= 0 or down >= 0:
            e(f"L{k}{tag} = {length}")
        e(f"LR{k}{tag} = {rate}")

    # Web flux over each adhering roller, upwind in the direction of travel
    # (physics-notes 7, 9): q_n = v_n (1 - e_{n-1}) when v_n >= 0, v_n (1 - e_n) when
    # v_n < 0; the section boundaries' strains beyond the end rollers.
    if ri[n_r - 1, K.RI_KIND] == K.KIND_REWIND:
        strain_exit = f"E{n_s - 1}{tag}"
    else:
        strain_exit = src.gp(K.GP_EXIT_STRAIN)
    for i in range(n_r):
        strain_up = src.gp(K.GP_WOUND_STRAIN) if i == 0 else f"E{i - 1}{tag}"
        strain_down = f"E{i}{tag}" if i < n_s else strain_exit
        e(f"Q{i}{tag} = V{i}{tag} * (1.0 - ({strain_up} if V{i}{tag} >= 0.0 else {strain_down}))")

    # Span tensions, paper {5} / {9} / {10} in flux form.
    for k in range(n_s):
        net = f"(Q{k + 1}{tag} - Q{k}{tag} + (1.0 - E{k}{tag}) * LR{k}{tag})"
        if si[k, K.SI_DANCER_UP] >= 0 or si[k, K.SI_DANCER_DOWN] >= 0:
            put(si[k, K.SI_TENSION], f"{src.sp(k, K.SP_EA)} * {net} / L{k}{tag}")
        else:
            put(si[k, K.SI_TENSION], f"{src.sp(k, K.SP_EA)} * {net} * {src.sp(k, K.SP_INV_LENGTH)}")
    put(int(gp[K.GP_INFLOW]), f"Q0{tag}")
    put(int(gp[K.GP_OUTFLOW]), f"Q{n_r - 1}{tag}")

    # Rollers: torques, controllers, the dancer arm (paper {3}, {4}, {6}, {7}, {8}).
    for i in range(n_r):
        kind, control = ri[i, K.RI_KIND], ri[i, K.RI_CONTROL]
        radius = f"R{i}{tag}"
        t_in = y(si[i - 1, K.SI_TENSION]) if i > 0 else src.gp(K.GP_ENTRY_TENSION)
        if i < n_s:
            t_out = y(si[i, K.SI_TENSION])
        elif kind == K.KIND_REWIND:
            t_out = "0.0"
        else:
            t_out = src.gp(K.GP_EXIT_TENSION)
        k_omega = ri[i, K.RI_OMEGA]
        omega = y(k_omega)
        torque = f"T{i}{tag}"
        e(f"{torque} = {radius} * ({t_out} - {t_in}) - {src.rp(i, K.RP_VISCOUS)} * {omega}")
        # friction.scheduled_loads, written out: applied torques, brake levels at t
        brake, band = f"BT{i}{tag}", f"BW{i}{tag}"
        e(f"{brake} = 0.0")
        e(f"{band} = 0.0")
        if i in disturbed:
            e("applied = 0.0")
            e("for d in range(di.shape[0]):")
            e(f"    if di[d, {K.DI_ROLLER}] == {i} and df[d, {K.DF_START}] <= {t} < df[d, {K.DF_END}]:")
            e(f"        level = df[d, {K.DF_TORQUE}] + df[d, {K.DF_RATE}] * ({t} - df[d, {K.DF_START}])")
            e(f"        if di[d, {K.DI_KIND}] == {K.LOAD_TORQUE}:")
            e("            applied += level")
            e(f"        elif di[d, {K.DI_KIND}] == {K.LOAD_FRICTION_BRAKE}:")
            e(f"            {brake} += level")
            e("        else:")
            e(f"            {band} += level")
            e(f"{torque} += applied")

        def friction_and_acceleration(inverse_inertia):
            # stuck: no acceleration; else the running friction opposes the motion
            if i not in coulomb:
                put(k_omega, f"{torque} * {inverse_inertia}")
                return
            written.add(k_omega)
            e(f"{dy(k_omega)} = 0.0")
            e(f"if st{i} == 0:")
            e(f"    if dr{i} != 0.0:")
            # friction.running_friction, written out: a call would make every live
            # floating-point value spill around it (all xmm registers are caller-saved)
            e(f"        friction = {src.rp(i, K.RP_COULOMB)}")
            e(f"        if {src.rp(i, K.RP_STRIBECK_SPEED)} > 0.0:")
            e(f"            xs = {omega} / {src.rp(i, K.RP_STRIBECK_SPEED)}")
            e(f"            friction += ({src.rp(i, K.RP_STATIC)} - {src.rp(i, K.RP_COULOMB)}) * math.exp(-xs * xs)")
            if ri[i, K.RI_FRICTION_BRAKE] != 0:
                e(f"        friction += {brake}")
            if ri[i, K.RI_BAND_BRAKE] != 0:
                e(f"        friction += {src.rp(i, K.RP_RADIUS)} * band_brake_drag(np.int64({i}), dr{i}, {band}, rp)")
            e(f"        {torque} -= friction * dr{i}")
            e(f"    {dy(k_omega)} = {torque} * {inverse_inertia}")

        if control == K.CTRL_NONE:
            e(f"tq{i} = {torque}")
            friction_and_acceleration(src.rp(i, K.RP_INV_INERTIA))
        else:
            speed = f"V{i}{tag}"
            inv_j = f"IJ{i}{tag}"
            # rhs.roller_inverse_inertia: 1 / J(R), J(R) = J_const + (pi/2) rho w (R^4 - R_core^4)
            coef = src.rp(i, K.RP_WOUND_COEF)
            e(f"if {coef} == 0.0:")
            e(f"    {inv_j} = {src.rp(i, K.RP_INV_INERTIA)}")
            e("else:")
            e(f"    r2 = {radius} * {radius}")
            e(f"    c2 = {src.rp(i, K.RP_CORE_RADIUS)} * {src.rp(i, K.RP_CORE_RADIUS)}")
            e(f"    {inv_j} = 1.0 / ({src.rp(i, K.RP_INERTIA)} + {coef} * (r2 * r2 - c2 * c2))")
            current = f"C{i}{tag}"
            if control in (K.CTRL_SPEED_PI, K.CTRL_DANCER_TRIM):
                e(f"ref = {src.rp(i, K.RP_SPEED_RATIO)} * {v}")
                if control == K.CTRL_DANCER_TRIM:
                    dancer = ri[i, K.RI_TRIM_DANCER]
                    k_trim = ri[i, K.RI_TRIM_INT]
                    e(f"angle_error = {src.rp(i, K.RP_TRIM_SETPOINT)} - {y(ri[dancer, K.RI_GAMMA])}")
                    e(f"ref += {src.rp(i, K.RP_TRIM_KP)} * angle_error + {y(k_trim)}")
                    put(k_trim, f"{src.rp(i, K.RP_TRIM_KI)} * angle_error")
                e(f"error = ref - {speed}")
                e("feedforward = 0.0")
                e(f"if {src.rp(i, K.RP_FEEDFORWARD)} != 0.0:")
                e(f"    accel_ref = {src.rp(i, K.RP_SPEED_RATIO)} * {a}")
                e(f"    feedforward = accel_ref / ({radius} * {inv_j}) * {src.rp(i, K.RP_INV_TORQUE_PER_AMP)}")
                # speed_loop_current: PI with saturation, conditional integration
                k_int = ri[i, K.RI_SPEED_INT]
                limit = src.rp(i, K.RP_CURRENT_LIMIT)
                written.add(k_int)
                e(f"command = {src.rp(i, K.RP_KP)} * error + {y(k_int)} + feedforward")
                e(f"{dy(k_int)} = 0.0")
                e(f"if command > {limit}:")
                e(f"    {current} = {limit}")
                e("    if error < 0.0:")
                e(f"        {dy(k_int)} = {src.rp(i, K.RP_KI)} * error")
                e(f"elif command < -{limit}:")
                e(f"    {current} = -{limit}")
                e("    if error > 0.0:")
                e(f"        {dy(k_int)} = {src.rp(i, K.RP_KI)} * error")
                e("else:")
                e(f"    {current} = command")
                e(f"    {dy(k_int)} = {src.rp(i, K.RP_KI)} * error")
            elif control == K.CTRL_TORQUE:
                sense = "-1.0" if kind == K.KIND_UNWIND else "1.0"
                limit = src.rp(i, K.RP_CURRENT_LIMIT)
                e(f"{current} = {sense} * {src.rp(i, K.RP_HOLD_TENSION)} * {radius} * "
                  f"{src.rp(i, K.RP_INV_TORQUE_PER_AMP)}")
                e(f"{current} = min(max({current}, -{limit}), {limit})")
            elif control == K.CTRL_CURRENT:
                limit = src.rp(i, K.RP_CURRENT_LIMIT)
                e(f"{current} = min(max({src.rp(i, K.RP_HOLD_TENSION)}, -{limit}), {limit})")
            else:
                e(f"{current} = 0.0")
            e(f"{torque} += {src.rp(i, K.RP_TORQUE_PER_AMP)} * {current}")
            if control == K.CTRL_SHAFT_TORQUE:
                e(f"{torque} += {src.rp(i, K.RP_SHAFT_TORQUE)}")
            e(f"tq{i} = {torque}")
            if control == K.CTRL_IDEAL:
                put(k_omega, f"{src.rp(i, K.RP_SPEED_RATIO)} * {a} / {radius}")
            else:
                friction_and_acceleration(inv_j)
            k_radius = ri[i, K.RI_RADIUS]
            if k_radius >= 0:
                # one web thickness per turn: dR/dt = -/+ h v / (2 pi R) (physics-notes 2)
                sense = "-1.0" if kind == K.KIND_UNWIND else "1.0"
                put(k_radius, f"{sense} * {src.rp(i, K.RP_RADIUS_RATE)} * {omega}")

        if kind == K.KIND_DANCER:
            gamma, gamma_rate = y(ri[i, K.RI_GAMMA]), y(ri[i, K.RI_GAMMA_RATE])
            put(ri[i, K.RI_GAMMA], gamma_rate)
            # paper {8}, each tension's moment arm equal to dL/dgamma (physics-notes 2)
            e(f"arm_torque = (-{src.rp(i, K.RP_PIVOT_DAMPING)} * {gamma_rate} - {src.rp(i, K.RP_SPRING)} * {gamma}"
              f" + {src.rp(i, K.RP_LOADING)} - ({t_in} * {src.rp(i, K.RP_ARM_IN)} + {t_out} * "
              f"{src.rp(i, K.RP_ARM_OUT)}) * CG{i}{tag} + {src.rp(i, K.RP_GRAVITY)} * SG{i}{tag})")
            put(ri[i, K.RI_GAMMA_RATE], f"arm_torque / {src.rp(i, K.RP_ARM_INERTIA)}")
    return written


def generate_source(ri, si, gp, di, n_y) -> str:
    """Python source of ``integrate_rk4_specialised`` for this topology."""
    ri = np.asarray(ri)
    si = np.asarray(si)
    n_r = ri.shape[0]
    coulomb = _coulomb_rollers(ri)
    slip_rollers = _slip_rollers(ri, gp)
    disturbed = set(int(d) for d in di[:, K.DI_ROLLER])
    src = _Source()
    body = _Source()
    body.params = src.params

    y = lambda j: f"x{j}"  # noqa: E731  (state j; y0 is the argument)
    # States whose rate is identically zero in this path (a slip-capable roller's sliding
    # distance and friction energy while every roller sticks) are left out of the stages
    # and the update: the general kernel adds 0.0 to them, which changes nothing for
    # these non-negative states, so the numbers stay identical.
    zero_rate: set[int] = set()

    def rhs(ind, state, out, t, v, a, tag):
        written = _emit_rhs(body, ind, ri, si, gp, disturbed, state, out, t, v, a, tag)
        zero_rate.update(j for j in range(n_y) if j not in written)

    def friction_modes(ind, t):
        """update_friction_modes: stiction and the Coulomb sign for the coming step."""
        body.emit(ind, "changed = False")
        for i in coulomb:
            omega = y(ri[i, K.RI_OMEGA])
            body.emit(ind, "new_stuck = 0")
            body.emit(ind, "new_direction = 0.0")
            if ri[i, K.RI_FRICTION_BRAKE] == 0 and ri[i, K.RI_BAND_BRAKE] == 0:
                # friction.dry_friction_from without brakes: the bearing's breakaway torque
                # alone, a parameter read before the loop (no array access in the step loop)
                body.emit(ind, f"if {body.rp(i, K.RP_STATIC)} > 0.0:")
            else:
                body.emit(ind, f"if dry_friction_from(np.int64({i}), BT{i}, BW{i}, ri, rp):")
            body.emit(ind, f"    if {omega} > 0.0:")
            body.emit(ind, "        new_direction = 1.0")
            body.emit(ind, f"    elif {omega} < 0.0:")
            body.emit(ind, "        new_direction = -1.0")
            body.emit(ind, "    else:")
            body.emit(ind, f"        if abs(tq{i}) <= breakaway_from(np.int64({i}), tq{i}, BT{i}, BW{i}, ri, rp):")
            body.emit(ind, "            new_stuck = 1")
            body.emit(ind, "        else:")
            body.emit(ind, f"            new_direction = 1.0 if tq{i} > 0.0 else -1.0")
            body.emit(ind, f"if new_stuck != st{i} or new_direction != dr{i}:")
            body.emit(ind, "    changed = True")
            body.emit(ind, f"    st{i} = new_stuck")
            body.emit(ind, f"    dr{i} = new_direction")

    def store_state(ind):
        """The scalars into the general kernel's arrays (save points and failures only)."""
        for j in range(n_y):
            body.emit(ind, f"y[{j}] = x{j}")
        for i in coulomb:
            body.emit(ind, f"stuck[{i}] = st{i}")
            body.emit(ind, f"direction[{i}] = dr{i}")

    b = body.emit
    for j in range(n_y):
        b(1, f"x{j} = y0[{j}]")
    for i in coulomb:
        b(1, f"st{i} = 0")
        b(1, f"dr{i} = 0.0")
    b(1, "v0, a0 = profile_speed_accel(t0, knot_t, knot_v, rounding)")
    rhs(1, y, lambda j: f"k1_{j}", "t0", "v0", "a0", "")
    friction_modes(1, "t0")
    b(1, "slipping = False")
    b(1, "for n in range(n_steps + 1):")
    b(2, "t = t0 + n * dt")
    if slip_rollers:
        # Slow path: a step that starts with a roller slipping, or with a sticking
        # roller's tension ratio outside its static capstan cone (update_stick_slip_modes'
        # test, same expressions), runs the general kernel's step on its arrays. Every
        # other step is adhesion for the general kernel too: the fast path below.
        enter = []
        for i in slip_rollers:
            t_in, t_out = _tensions_around(src, i, ri, si, y)
            limit = src.rp(i, K.RP_CAPSTAN_STATIC)
            enter.append(f"({t_out} > {limit} * {t_in}) | ({t_out} * {limit} < {t_in})")
        b(2, "if slipping or " + " or ".join(enter) + ":")
        store_state(3)
        b(3, "status, element, row, v0, a0 = general_step(")
        b(4, "n, n_steps, save_every, t0, dt, half, sixth, t, v0, a0, row, y, w_stage, w_k1, w_k2, w_k3, w_k4,")
        b(4, "ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,")
        b(4, "out_t, out_y, out_roller, out_span, events, event_count)")
        b(3, "if status != STATUS_OK:")
        b(4, "return status, n, element, row")
        b(3, "if n == n_steps:")
        b(4, "break")
        for j in range(n_y):
            b(3, f"x{j} = y[{j}]")
        for i in coulomb:
            b(3, f"st{i} = stuck[{i}]")
            b(3, f"dr{i} = direction[{i}]")
        b(3, "slipping = " + " or ".join(f"slip_mode[{i}] != 0" for i in slip_rollers))
        b(3, "continue")
    rhs(2, y, lambda j: f"k1_{j}", "t", "v0", "a0", "")
    friction_modes(2, "t")
    b(2, "if changed:")
    rhs(3, y, lambda j: f"k1_{j}", "t", "v0", "a0", "")
    # check_state's conditions, without branches; any hit (or a non-finite state) is
    # re-checked by the general check_state, which names the status and the element.
    total = " + ".join(["0.0"] + [y(j) for j in range(n_y)])
    bad = []
    for k in range(si.shape[0]):
        tension = y(si[k, K.SI_TENSION])
        bad += [f"({tension} > {src.gp(K.GP_TENSION_RUNAWAY)})", f"({tension} < 0.0)"]
    for i in range(n_r):
        bad.append(f"(abs(V{i}) > {src.gp(K.GP_SPEED_RUNAWAY)})")
        if ri[i, K.RI_KIND] == K.KIND_UNWIND:
            bad.append(f"({y(ri[i, K.RI_RADIUS])} <= {src.rp(i, K.RP_CORE_RADIUS)})")
        if ri[i, K.RI_KIND] == K.KIND_DANCER:
            bad.append(f"(abs({y(ri[i, K.RI_GAMMA])}) >= {src.rp(i, K.RP_ANGLE_LIMIT)})")
    b(2, f"total = {total}")
    b(2, "bad = " + " | ".join(bad))
    b(2, "status = STATUS_OK")
    b(2, "if bad or not math.isfinite(total):")
    store_state(3)
    b(3, "status, element = check_outputs(t, v0, a0, y, k_work, ri, rp, si, sp, gp, di, df, stuck, "
         "direction, slip_mode, ro, so)")
    b(2, "if n % save_every == 0 or status != STATUS_OK:")
    store_state(3)
    b(3, "refresh_outputs(t, v0, a0, y, k_work, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so)")
    b(3, "out_t[row] = t")
    b(3, "out_y[row, :] = y")
    b(3, "out_roller[row, :, :] = ro")
    b(3, "out_span[row, :, :] = so")
    b(3, "row += 1")
    b(2, "if status != STATUS_OK:")
    b(3, "return status, n, element, row")
    b(2, "if n == n_steps:")
    b(3, "break")
    b(2, "t_half = t + half")
    b(2, "t_next = t0 + (n + 1) * dt")
    b(2, "v_half, a_half = profile_speed_accel(t_half, knot_t, knot_v, rounding)")
    b(2, "v0, a0 = profile_speed_accel(t_next, knot_t, knot_v, rounding)")
    stage = lambda j: f"z{j}"  # noqa: E731
    for stage_k, (factor, source, out, tt, vv, aa) in enumerate([
            ("half", "k1_", "k2_", "t_half", "v_half", "a_half"),
            ("half", "k2_", "k3_", "t_half", "v_half", "a_half"),
            ("dt", "k3_", "k4_", "t_next", "v0", "a0")]):
        for j in range(n_y):
            if j not in zero_rate:
                b(2, f"z{j} = x{j} + {factor} * {source}{j}")
        rhs(2, stage, lambda j, out=out: f"{out}{j}", tt, vv, aa, f"_{stage_k + 2}")
    for j in range(n_y):
        if j not in zero_rate:
            b(2, f"x{j} += sixth * (k1_{j} + 2.0 * (k2_{j} + k3_{j}) + k4_{j})")
    # stop_at_zero_crossing: clamp a roller whose speed crossed zero against its friction
    for i in coulomb:
        omega = y(ri[i, K.RI_OMEGA])
        b(2, f"if st{i} == 0 and {omega} * dr{i} < 0.0:")
        b(3, f"{omega} = 0.0")
    b(1, "return STATUS_OK, n_steps, -1, row")

    head = [
        '"""Generated by webline.kernel.specialise: the RK4 loop of one line topology.',
        "",
        "Do not edit: regenerated from the general kernel's equations when missing.",
        "Topology (kind, control, state indices per roller; tension state, dancers per span):",
    ]
    for i in range(n_r):
        head.append(f"  roller {i}: kind {ri[i, K.RI_KIND]} control {ri[i, K.RI_CONTROL]} "
                    f"omega y{ri[i, K.RI_OMEGA]} coulomb {ri[i, K.RI_HAS_COULOMB]}")
    batch = _batch_source()
    head += ['"""', "", "import math", "", "import numba", "import numpy as np", "",
             "from webline.kernel.friction import band_brake_drag, breakaway_from, dry_friction_from",
             "from webline.kernel.integrate import check_outputs, general_step, refresh_outputs",
             "from webline.kernel.profile import profile_speed_accel",
             "", f"STATUS_OK = {K.STATUS_OK}", "", "",
             '@numba.njit(cache=True, error_model="numpy", nogil=True)  # nogil: as integrate_rk4_general',
             "def integrate_rk4_specialised(",
             "    y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,",
             "    out_t, out_y, out_roller, out_span, events, event_count,",
             "):",
             "    # arrays of the general kernel, used at save points and failures only",
             "    n_r = ri.shape[0]",
             "    y = y0.copy()",
             f"    k_work = np.empty({n_y})",
             f"    w_stage = np.empty({n_y})  # the general step's stage arrays (slow path)",
             f"    w_k1 = np.empty({n_y})",
             f"    w_k2 = np.empty({n_y})",
             f"    w_k3 = np.empty({n_y})",
             f"    w_k4 = np.empty({n_y})",
             f"    ro = np.zeros((n_r, {K.N_RO}))",
             f"    so = np.zeros((si.shape[0], {K.N_SO}))",
             "    stuck = np.zeros(n_r, dtype=np.int64)",
             "    direction = np.zeros(n_r)",
             "    slip_mode = np.zeros(n_r, dtype=np.int64)",
             "    for i in range(n_r):",
             f"        ro[i, {K.RO_CAPSTAN_NOW_STATIC}] = rp[i, {K.RP_CAPSTAN_STATIC}]",
             f"        ro[i, {K.RO_CAPSTAN_NOW_KINETIC}] = rp[i, {K.RP_CAPSTAN_KINETIC}]",
             "    half = 0.5 * dt",
             "    sixth = dt / 6.0",
             "    row = 0",
             "    element = -1",
             f"    rounding = gp[{K.GP_ROUNDING}]",
             "    # parameter values, read once (the topology is in the code, the values are not)"]
    for name, expr in sorted(src.params.items()):
        head.append(f"    {name} = {expr}")
    return "\n".join(head + body.lines) + "\n\n\n" + batch


def _batch_source() -> str:
    """The sweep's batch loop (webline.sweep.batch.run_batch_general) calling the
    generated integrator: its own source with one name changed, so that the two
    loops cannot drift apart."""
    import inspect

    from ..sweep import batch

    text = inspect.getsource(batch.run_batch_general)
    text = text.replace("def run_batch_general(", "def run_batch_specialised(")
    text = text.replace("integrate_rk4(", "integrate_rk4_specialised(")
    names = ", ".join(n for n in ("OC_ELEMENT", "OC_EVENTS", "OC_ROWS", "OC_STATUS", "OC_STEP", "reduce_traces"))
    return f"from webline.sweep.batch import {names}  # noqa: E402\n\n\n" + text


def _kernel_dir() -> Path:
    env = os.environ.get("WEBLINE_KERNEL_DIR")
    if env:
        return Path(env)
    numba_cache = os.environ.get("NUMBA_CACHE_DIR")
    if numba_cache:
        return Path(numba_cache) / "webline-kernels"
    # next to numba's own cache of the kernel files when no cache folder is set
    here = Path(__file__).resolve().parent / "__pycache__" / "webline-kernels"
    try:
        here.mkdir(parents=True, exist_ok=True)
        if os.access(here, os.W_OK):
            return here
    except OSError:
        pass
    return Path(tempfile.gettempdir()) / "webline-kernels"


def specialised_kernel(ri, si, gp, di, n_y):
    """The generated kernel for this line's topology, or None if it is not covered."""
    module = _module(ri, si, gp, di, n_y)
    return None if module is None else module.integrate_rk4_specialised


def specialised_batch_kernel(ri, si, gp, di, n_y, n_steps):
    """The generated batch loop for a stack of scenarios (leading axis: scenario), or
    None: when the scenarios do not all share one covered topology, when
    ``WEBLINE_KERNEL=general``, or (by default) when the stack has fewer than
    ``SPECIALISE_FROM_STEPS`` scenario-steps in all."""
    from .integrate import SPECIALISE_FROM_STEPS

    choice = os.environ.get("WEBLINE_KERNEL", "auto")
    if choice == "general" or (choice != "specialised" and int(np.sum(n_steps)) < SPECIALISE_FROM_STEPS):
        return None
    key = topology_key(ri[0], si[0], gp[0], di[0], n_y)
    if any(topology_key(ri[s], si[s], gp[s], di[s], n_y) != key for s in range(1, ri.shape[0])):
        return None
    module = _module(ri[0], si[0], gp[0], di[0], n_y)
    return None if module is None else module.run_batch_specialised


def _module(ri, si, gp, di, n_y):
    if not specialisable(ri, si, gp, di, n_y):
        return None
    key = topology_key(ri, si, gp, di, n_y)
    module = _loaded.get(key)
    if module is not None:
        return module
    source = generate_source(ri, si, gp, di, n_y)
    digest = hashlib.sha256(source.encode()).hexdigest()[:16]
    folder = _kernel_dir()
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"rk4_{digest}.py"
    if not path.exists() or path.read_text() != source:
        temporary = path.with_suffix(f".{os.getpid()}.tmp")
        temporary.write_text(source)
        os.replace(temporary, path)  # atomic: concurrent processes see a whole file
    name = f"webline_generated_rk4_{digest}"
    module = sys.modules.get(name)
    if module is None:
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    _loaded[key] = module
    return module
