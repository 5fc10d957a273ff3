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

Bit-identical to the general kernel by construction: every equation is a call to the
same scalar function the general kernel calls (:mod:`webline.kernel.equations`,
:mod:`webline.kernel.friction`; emitted by :mod:`webline.kernel.generate_rhs`), on the
scalar locals instead of values read from arrays; only indexing is resolved at
generation time, and what remains written here is the RK4 update and the order of the
calls, the general step's. Anything the generator has no equations for is refused by
:func:`specialisable` (``GENERATED_*``), so it runs the general kernel. Save points,
failures and the per-roller outputs are computed by the general code itself
(:func:`webline.kernel.outputs.refresh_outputs`, :func:`~webline.kernel.outputs.check_state`),
on the same state.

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
``cache=True`` like every other kernel (:mod:`webline.kernel.generated`).

Without slip models the loop saves only the time, the state and the friction modes, and
:func:`webline.kernel.outputs.fill_outputs` computes the outputs of those rows after it
(the same calls on the same values): the loop then calls no general right-hand side, so
it compiles on its own, in a second process while this one compiles the stability
estimate's right-hand side (:mod:`webline.compile_ahead`).
"""

from __future__ import annotations

import numpy as np

from . import layout as K
from .generate_rhs import Source, coulomb_rollers, emit_rhs, tensions_around
from .parts import needed_parts

#: Bump when the generator's output changes in a way the source hash would not show.
GENERATOR_VERSION = 17  # 11: slack spans and Kelvin-Voigt spans (physics-notes 10); 12: the linear dancer; 13: the nip
# 14: the tension controls and the filtered load cells (issue 15); 15: k2 + k3 carried as one sum;
# 16: save points and failure checks call the right-hand side without the parts the line lacks;
# 17: without slip models the outputs are computed after the loop (outputs.fill_outputs)

#: Runs this long (or longer) use the generated kernel by default: at about 0.5 us
#: saved per step, 100,000 steps are worth a compilation that is then cached.
SPECIALISE_FROM_STEPS = 100_000



#: What the generator writes equations for (:mod:`webline.kernel.generate_rhs`). Any other
#: code (a kind, controller, slip model or load added to the layout later) is refused by
#: :func:`specialisable` until the generator learns it: it would otherwise run as the
#: nearest branch the generator has, silently.
GENERATED_KINDS = frozenset({K.KIND_UNWIND, K.KIND_IDLER, K.KIND_DANCER, K.KIND_DRIVEN, K.KIND_REWIND,
                             K.KIND_LINEAR_DANCER,
                             K.KIND_NIP})  # a nip's shaft is a roller's; its grip is in the slip test below
GENERATED_CONTROLS = frozenset({K.CTRL_NONE, K.CTRL_SPEED_PI, K.CTRL_IDEAL, K.CTRL_DANCER_TRIM, K.CTRL_TORQUE,
                                K.CTRL_CURRENT, K.CTRL_SHAFT_TORQUE,
                                K.CTRL_TENSION_TRIM, K.CTRL_WINDER_TENSION})  # issue 15's tension controls
GENERATED_SLIP_MODELS = frozenset({K.SLIP_NONE, K.SLIP_STICK_SLIP, K.SLIP_DWIVEDULA_PAGILLA})
GENERATED_LOADS = frozenset({K.LOAD_TORQUE, K.LOAD_FRICTION_BRAKE, K.LOAD_BAND_WEIGHT, K.LOAD_ACTUATOR_FORCE})
#: Roller columns the generator reads (or whose non-default values it refuses below).
GENERATED_RI_COLUMNS = frozenset({
    K.RI_KIND, K.RI_CONTROL, K.RI_OMEGA, K.RI_RADIUS, K.RI_SPEED_INT, K.RI_TRIM_INT, K.RI_GAMMA, K.RI_GAMMA_RATE,
    K.RI_TRIM_DANCER, K.RI_HAS_COULOMB, K.RI_SLIP_MODEL, K.RI_SLIDE, K.RI_ENERGY, K.RI_SFDR_TORQUE, K.RI_WEB_SPEED,
    K.RI_BAND_BRAKE, K.RI_VARIABLE_COF, K.RI_FRICTION_BRAKE,
    K.RI_CARRIAGE, K.RI_CARRIAGE_RATE, K.RI_TRIM_POSITION,  # the linear dancer
    K.RI_CELL_FILTER, K.RI_TENSION_CELL, K.RI_TENSION_INT, K.RI_DIAMETER,  # tension control (issue 15)
})
GENERATED_SI_COLUMNS = frozenset({K.SI_TENSION, K.SI_DANCER_UP, K.SI_DANCER_DOWN, K.SI_DAMPED})


def _only(values, allowed) -> bool:
    return all(int(v) in allowed for v in np.asarray(values).ravel())


def _unknown_columns_unused(table, known) -> bool:
    """Columns the generator does not know hold only their 'absent' values (-1 or 0)."""
    unknown = [c for c in range(table.shape[1]) if c not in known]
    return not unknown or not np.any((table[:, unknown] != 0) & (table[:, unknown] != -1))


def specialisable(ri, si, gp, di, n_y) -> bool:
    """True if the generated kernel covers this line: spans between consecutive
    rollers, kinds, controllers and loads the generator writes (``GENERATED_*``), no
    roller or span column it does not know in use, and slip models (if any) only
    ``stick_slip`` and ``dwivedula_pagilla`` with constant capstan limits (no air film,
    no slip-speed dependent COF). Whitworth, SFDR and regularized rollers keep the
    general kernel, as does anything new until the generator learns it."""
    ri, si, di = np.asarray(ri), np.asarray(si), np.asarray(di)
    n_r, n_s = ri.shape[0], si.shape[0]
    if n_r < 2 or n_s != n_r - 1:
        return False
    if not (_only(ri[:, K.RI_KIND], GENERATED_KINDS) and _only(ri[:, K.RI_CONTROL], GENERATED_CONTROLS)
            and _only(ri[:, K.RI_SLIP_MODEL], GENERATED_SLIP_MODELS) and _only(di[:, K.DI_KIND], GENERATED_LOADS)):
        return False
    if not (_unknown_columns_unused(ri, GENERATED_RI_COLUMNS) and _unknown_columns_unused(si, GENERATED_SI_COLUMNS)):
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


def topology_key(ri, si, gp, di, n_y) -> tuple:
    """Everything the generated source depends on (not the parameter values)."""
    return (GENERATOR_VERSION, n_y, ri.tobytes(), ri.shape, si.tobytes(), si.shape,
            int(gp[K.GP_INFLOW]), int(gp[K.GP_OUTFLOW]), gp[K.GP_ANY_SLIP] != 0.0,
            tuple(sorted(set(di[:, K.DI_ROLLER].tolist()))), needed_parts(ri, gp))


def generate_source(ri, si, gp, di, n_y) -> str:
    """Python source of ``integrate_rk4_specialised`` for this topology."""
    ri = np.asarray(ri)
    si = np.asarray(si)
    n_r = ri.shape[0]
    coulomb = coulomb_rollers(ri)
    slip_rollers = _slip_rollers(ri, gp)
    # Without slip models a save point's outputs are a function of the time, the state and
    # the friction modes: the loop saves those, and outputs.fill_outputs computes the rest
    # after it, so the loop compiles without the general right-hand side (compile_ahead).
    after = not slip_rollers
    disturbed = set(int(d) for d in di[:, K.DI_ROLLER])
    src = Source()
    body = Source()
    body.params = src.params

    y = lambda j: f"x{j}"  # noqa: E731  (state j; y0 is the argument)
    # States whose rate is identically zero in this path (a slip-capable roller's sliding
    # distance and friction energy while every roller sticks) are left out of the stages
    # and the update: the general kernel adds 0.0 to them, which changes nothing for
    # these non-negative states, so the numbers stay identical.
    zero_rate: set[int] = set()

    def friction_modes(ind, t):
        """update_friction_modes: stiction and the Coulomb sign for the coming step."""
        body.emit(ind, "changed = False")
        for i in coulomb:
            omega = y(ri[i, K.RI_OMEGA])
            static = body.rp(i, K.RP_STATIC)
            if ri[i, K.RI_FRICTION_BRAKE] == 0 and ri[i, K.RI_BAND_BRAKE] == 0:
                # without brakes the breakaway torque is the bearing's alone, a parameter read
                # before the loop (no array access and no call in the step loop)
                dry, hold = f"{static} > 0.0", static
            else:
                brakes = (f"{static}, {ri[i, K.RI_FRICTION_BRAKE]}, BT{i}, {ri[i, K.RI_BAND_BRAKE]}, BW{i}, "
                          f"{body.rp(i, K.RP_RADIUS)}, {body.rp(i, K.RP_BRAKE_CAPSTAN)}")
                dry, hold = f"has_dry_friction({brakes})", f"breakaway(tq{i}, {brakes})"
            body.emit(ind, f"new_stuck, new_direction = friction_mode({dry}, {omega}, tq{i}, {hold})")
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
    # the one copy of the right-hand side (emitted in the loop below)
    stage_rhs = Source()
    stage_rhs.params = src.params
    written = emit_rhs(stage_rhs, 3, ri, si, gp, disturbed, lambda j: f"z{j}", lambda j: f"p{j}",
                       "t_stage", "v_stage", "a_stage", "")
    zero_rate.update(j for j in range(n_y) if j not in written)
    live = [j for j in range(n_y) if j not in zero_rate]
    # numba wants a variable the loop assigns defined before it (stage 0 sets them)
    for j in live:
        b(1, f"p{j} = k1_{j} = k2_{j} = 0.0")
    for i in coulomb:
        b(1, f"st{i} = 0")
        b(1, f"dr{i} = 0.0")
    b(1, "v0, a0 = profile_speed_accel(t0, knot_t, knot_v, rounding)")
    # No evaluation at t0 before the loop (the general kernel's first one decides the
    # friction modes at t0, then its first step evaluates k1 under them): here step 0's
    # first pass below decides them from the same torques (which do not depend on the
    # modes) and its second pass evaluates k1 under them, the same numbers.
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
            t_in, t_out = tensions_around(src, i, ri, si, y)
            limit = src.rp(i, K.RP_CAPSTAN_STATIC)
            if ri[i, K.RI_KIND] == K.KIND_NIP:  # the cone widened by the nip's grip (physics-notes 10)
                grip = src.rp(i, K.RP_NIP_GRIP_STATIC)
                enter.append(f"cone_exit_with_grip({t_in}, {t_out}, {limit}, {grip}) != 0")
            else:
                enter.append(f"cone_exit({t_in}, {t_out}, {limit}) != 0")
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

    def check_and_save(ind, on_last):
        """check_state's conditions, without branches; any hit (or a non-finite state)
        is re-checked by the general check_state, which names the status and the
        element (a slack span, tension < 0, is none: physics-notes 10); then the save
        point (the outputs too, or only what they depend on when they are computed
        after the loop), the return on a failure and ``on_last`` (lines) at the last step."""
        total = " + ".join(["0.0"] + [y(j) for j in range(n_y)])
        bad = []
        for k in range(si.shape[0]):
            tension = y(si[k, K.SI_TENSION])
            bad += [f"({tension} > {src.gp(K.GP_TENSION_RUNAWAY)})"]
        for i in range(n_r):
            bad.append(f"(abs(V{i}) > {src.gp(K.GP_SPEED_RUNAWAY)})")
            if ri[i, K.RI_KIND] == K.KIND_UNWIND:
                bad.append(f"({y(ri[i, K.RI_RADIUS])} <= {src.rp(i, K.RP_CORE_RADIUS)})")
            if ri[i, K.RI_KIND] == K.KIND_DANCER:
                bad.append(f"(abs({y(ri[i, K.RI_GAMMA])}) >= {src.rp(i, K.RP_ANGLE_LIMIT)})")
            if ri[i, K.RI_KIND] == K.KIND_LINEAR_DANCER:  # a carriage at a stop of its guide
                position = y(ri[i, K.RI_CARRIAGE])
                bad += [f"({position} <= {src.rp(i, K.RP_TRAVEL_MIN)})",
                        f"({position} >= {src.rp(i, K.RP_TRAVEL_MAX)})"]
        b(ind, f"total = {total}")
        b(ind, "bad = " + " | ".join(bad))
        b(ind, "status = STATUS_OK")
        b(ind, "if bad or not math.isfinite(total):")
        store_state(ind + 1)
        if after:
            # check_state reads the state and the rollers' speeds only: the speeds this
            # stage just computed, the right-hand side's at (t, y) (the same expressions)
            for i in range(n_r):
                b(ind + 1, f"ro[{i}, {K.RO_SPEED}] = V{i}")
            b(ind + 1, "status, element = check_state(y, ri, rp, si, gp, ro)")
        else:
            # a plain line: the general right-hand side without the optional elements' code,
            # the stability estimate's compile of it (parts.needed_parts); else the argument
            # left out, all of it, the same compile as every other caller's
            parts = "" if needed_parts(ri, gp) is not None else ", None"
            b(ind + 1, "status, element = check_outputs(t, y, k_work, ri, rp, si, sp, gp, knot_t, knot_v, di, df, "
                       f"stuck, direction, slip_mode, ro, so{parts})")
        b(ind, "if n % save_every == 0 or status != STATUS_OK:")
        store_state(ind + 1)
        if after:  # the outputs after the loop (fill_outputs)
            b(ind + 1, "save_state_row(row, t, y, stuck, direction, out_t, out_y, out_stuck, out_direction)")
        else:
            b(ind + 1, "refresh_outputs(t, y, k_work, ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, "
                       f"slip_mode, ro, so{parts})")
            b(ind + 1, "save_row(row, t, y, ro, so, out_t, out_y, out_roller, out_span)")
        b(ind + 1, "row += 1")
        b(ind, "if status != STATUS_OK:")
        b(ind + 1, "return status, n, element, row")
        b(ind, "if n == n_steps:")
        for line in on_last:
            b(ind + 1, line)
        b(ind, "t_half = t + half")
        b(ind, "t_next = t0 + (n + 1) * dt")
        b(ind, "v_half, a_half = profile_speed_accel(t_half, knot_t, knot_v, rounding)")
        b(ind, "v0, a0 = profile_speed_accel(t_next, knot_t, knot_v, rounding)")

    # All four stages in one loop over one copy of the right-hand side (its compile
    # time grows with the kernel's length, and this is most of it). Stage 0 is k1 at
    # the state itself: evaluated, the friction modes decided from it, and evaluated
    # again when one changed (the general step's order), then the check and the save
    # point; stage s = 1, 2, 3 takes the state x + h_s k_s (h = dt/2, dt/2, dt) and
    # gives k_{s+1} (the last one stays in p_). k2 and k3 enter the update only as
    # their sum, so one variable carries k2, then k2 + k3: the same sum rounded once.
    b(2, "stage = 0")
    b(2, "first_pass = True")
    b(2, "finished = False")
    b(2, "factor = 0.0")
    b(2, "t_stage = t")
    b(2, "v_stage = v0")
    b(2, "a_stage = a0")
    b(2, "while True:")
    b(3, "if stage == 0:")
    for j in range(n_y):
        b(4, f"z{j} = x{j}")
    b(3, "else:")
    for j in live:
        b(4, f"z{j} = x{j} + factor * p{j}")
    body.lines.extend(stage_rhs.lines)
    b(3, "if stage == 0:")
    b(4, "if first_pass:")
    b(5, "first_pass = False")
    friction_modes(5, "t")
    b(5, "if changed:")
    b(6, "continue")
    for j in live:
        b(4, f"k1_{j} = p{j}")
    check_and_save(4, ["finished = True", "break"])
    b(4, "factor = half")
    b(4, "t_stage = t_half")
    b(4, "v_stage = v_half")
    b(4, "a_stage = a_half")
    b(3, "elif stage == 1:")
    for j in live:
        b(4, f"k2_{j} = p{j}")
    b(3, "elif stage == 2:")
    for j in live:
        b(4, f"k2_{j} += p{j}")
    b(4, "factor = dt")
    b(4, "t_stage = t_next")
    b(4, "v_stage = v0")
    b(4, "a_stage = a0")
    b(3, "else:")
    b(4, "break")
    b(3, "stage += 1")
    b(2, "if finished:")
    b(3, "break")
    for j in live:
        b(2, f"x{j} += sixth * (k1_{j} + 2.0 * k2_{j} + p{j})")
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
    head += ['"""', "", "import math", "", "import numba", "import numpy as np", "",
             "from webline.kernel.batch import batch_loop",
             "from webline.kernel.equations.controls import (",
             "    constant_current, feedforward_current, held_tension_current, speed_loop_current, trimmed_reference,",
             ")",
             "from webline.kernel.equations.controls import (  # tension control (issue 15)",
             "    cell_filter_rate, cell_force, computed_radius_rate, table_tension, taper_tension, trim_integrates,",
             "    winder_torque,",
             ")",
             "from webline.kernel.actuator import scheduled_actuator_force",
             "from webline.kernel.equations.dancer import arm_acceleration, carriage_acceleration, carriage_lengthening",
             "from webline.kernel.equations.modes import cone_exit, cone_exit_with_grip, friction_mode",
             "from webline.kernel.equations.roller import (",
             "    angular_acceleration, inverse_inertia, radius_rate, set_speed_acceleration, shaft_torque,",
             "    wound_inertia,",
             ")",
             "from webline.kernel.equations.span import (",
             "    dancer_lengthening, span_strain, tension_rate, tension_rate_moving, upwind_flux,",
             ")",
             "from webline.kernel.equations.span import kelvin_voigt_tension, span_tension",
             "from webline.kernel.friction import (",
             "    band_drag, bearing_friction, breakaway, has_dry_friction, in_window, window_level,",
             ")",
             "from webline.kernel.integrate import general_step",
             "from webline.kernel.outputs import (",
             "    check_outputs, check_state, fill_outputs, refresh_outputs, save_row, save_state_row,",
             "    start_capstan_limits,",
             ")",
             "from webline.kernel.profile import profile_speed_accel",
             "", f"STATUS_OK = {K.STATUS_OK}", "", "",
             '@numba.njit(cache=True, error_model="numpy", nogil=True)  # nogil: as integrate_rk4_general']
    opening = ["    n_r = ri.shape[0]", "    y = y0.copy()"]
    if after:
        head += ["def integrate_states(",
                 "    y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,",
                 "    out_t, out_y, out_stuck, out_direction,",
                 "):",
                 "    # arrays, used at save points and failures only (ro: the speeds check_state reads)",
                 *opening]
    else:
        head += ["def integrate_rk4_specialised(",
                 "    y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,",
                 "    out_t, out_y, out_roller, out_span, events, event_count,",
                 "):",
                 "    # arrays of the general kernel, used at save points and failures only",
                 *opening,
                 f"    k_work = np.empty({n_y})",
                 f"    w_stage = np.empty({n_y})  # the general step's stage arrays (slow path)",
                 f"    w_k1 = np.empty({n_y})",
                 f"    w_k2 = np.empty({n_y})",
                 f"    w_k3 = np.empty({n_y})",
                 f"    w_k4 = np.empty({n_y})",
                 f"    so = np.zeros((si.shape[0], {K.N_SO}))",
                 "    slip_mode = np.zeros(n_r, dtype=np.int64)"]
    head += [f"    ro = np.zeros((n_r, {K.N_RO}))",
             "    stuck = np.zeros(n_r, dtype=np.int64)",
             "    direction = np.zeros(n_r)",
             "    start_capstan_limits(ro, rp)",
             "    half = 0.5 * dt",
             "    sixth = dt / 6.0",
             "    row = 0",
             "    element = -1",
             f"    rounding = gp[{K.GP_ROUNDING}]",
             "    # parameter values, read once (the topology is in the code, the values are not)"]
    for name, expr in sorted(src.params.items()):
        head.append(f"    {name} = {expr}")
    tail = _run_after_loop(needed_parts(ri, gp)) if after else []
    tail += ["", "", "# the batch loop of the sweeps over this kernel (one template: webline.kernel.batch)",
            'run_batch_specialised = batch_loop(integrate_rk4_specialised, "run_batch_" + __name__)']
    return "\n".join(head + body.lines + tail) + "\n"


def _run_after_loop(parts) -> list[str]:
    """``run_rk4`` of a line without slip models: the loop, then the outputs of the rows it
    saved (compiled as ``integrate_rk4_specialised``); and ``compiled_parts``, the two
    compiled functions it calls with arguments of the types it gives them (the calls
    written once, below)."""
    arguments = "y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df"
    loop = f"{arguments}, out_t, out_y, out_stuck, out_direction"
    fill = ("rows, out_t, out_y, out_stuck, out_direction, ri, rp, si, sp, gp, knot_t, knot_v, di, df, "
            f"out_roller, out_span{'' if parts is not None else ', None'}")
    return ["", "",
            f"def run_rk4({arguments},",
            "            out_t, out_y, out_roller, out_span, events, event_count):",
            '    """The run: the loop (integrate_states) saves the time, the state and the friction',
            "    modes; outputs.fill_outputs computes the outputs of those rows after it. Called as it",
            "    is by a fixed-step run (two compiled calls, nothing more to compile), and compiled",
            "    below as integrate_rk4_specialised for the sweeps' batch loop.\"\"\"",
            "    out_stuck = np.zeros((out_t.shape[0], ri.shape[0]), dtype=np.int64)",
            "    out_direction = np.zeros((out_t.shape[0], ri.shape[0]))",
            f"    status, n, element, rows = integrate_states({loop})",
            f"    fill_outputs({fill})",
            "    return status, n, element, rows",
            "", "",
            'integrate_rk4_specialised = numba.njit(cache=True, error_model="numpy", nogil=True)(run_rk4)',
            "", "",
            f"def compiled_parts({arguments},",
            "                   out_t, out_y, out_roller, out_span, events, event_count):",
            '    """(dispatcher, arguments) of each compiled function integrate_rk4_specialised calls,',
            "    the arguments of the types it calls them with (webline.compile_ahead).\"\"\"",
            "    out_stuck = np.zeros((1, ri.shape[0]), dtype=np.int64)",
            "    out_direction = np.zeros((1, ri.shape[0]))",
            "    rows = 0",
            f"    return [(integrate_states, ({loop})),",
            f"            (fill_outputs, ({fill}))]"]
