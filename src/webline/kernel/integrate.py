"""The paper's fixed-step RK4 with per-step mode evaluation, compiled whole.

Friction and slip modes are decided once at the start of each step from the state
there, and held for the four stages (:mod:`webline.kernel.switching`); a roller whose
speed crosses zero during a step while Coulomb friction opposes it is stopped exactly
at zero, and the next step decides whether stiction holds it. This module is the step
(:func:`general_step`), the integrators over it, and the choice between the general
kernel and the one generated for a line's topology (:func:`rk4_engine`).
"""

from __future__ import annotations

import math
import os

from .jit import numba
import numpy as np

from .layout import (
    GP_ANY_SLIP, GP_ROUNDING, N_RO, N_SO, RI_SLIP_MODEL, SLIP_SFDR, SLIP_WHITWORTH, STATUS_OK,
)
from .profile import profile_speed_accel
from .outputs import (  # noqa: F401  (re-exported: the generated kernels and the adaptive driver use them)
    check_outputs, check_state, record_roller_outputs, refresh_outputs, save_row, span_tensions_around,
    start_capstan_limits,
)
from .rhs import ALL_PARTS, line_rhs_at
from .switching import (  # noqa: F401  (re-exported, as above)
    project_slipping_run, stop_at_zero_crossing, update_friction_modes, update_stick_slip_modes,
    whitworth_projection,
)
from .generated import SPECIALISE_FROM_STEPS, specialised_kernel


@numba.njit(cache=True, error_model="numpy")
def general_step(
    n, n_steps, save_every, t0, dt, half, sixth, t, v0, a0, row, y, stage, k1, k2, k3, k4,
    ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,
    out_t, out_y, out_roller, out_span, events, event_count,
):
    """One step of :func:`integrate_rk4_general` on its arrays, from the state ``y`` at
    ``t = t0 + n dt`` (``v0``, ``a0``: the profile there): the slip and friction mode
    updates, the first stage, the check, the save (row ``row`` of ``out_*`` when due or
    on failure), and unless it failed or ``n == n_steps`` the four RK4 stages, the
    zero-crossing clamp and Whitworth's projection, ``y`` becoming the state at
    ``t0 + (n + 1) dt``. Returns (status, element, rows written, v0, a0 at the next step).

    The general kernel's loop body, shared with the generated kernels (their slow path:
    steps that start with a roller slipping or entering slip) so that the two cannot
    drift apart. Out of line (numba cannot inline a function of this many arguments),
    which also keeps it off the register allocation of the generated fast path."""
    n_y = y.shape[0]
    any_slip = gp[GP_ANY_SLIP] != 0.0
    rounding = gp[GP_ROUNDING]
    line_rhs_at(t, v0, a0, y, k1, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so, ALL_PARTS)
    changed = False
    if any_slip:
        changed = update_stick_slip_modes(t, y, ri, rp, si, sp, gp, so, ro, slip_mode, events, event_count)
    if update_friction_modes(t, y, ri, rp, ro, stuck, direction) or changed:
        line_rhs_at(t, v0, a0, y, k1, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so, ALL_PARTS)
    status, element = check_state(y, ri, rp, si, gp, ro)
    if n % save_every == 0 or status != STATUS_OK:
        record_roller_outputs(t, y, ri, rp, si, gp, ro, stuck, slip_mode, so)
        save_row(row, t, y, ro, so, out_t, out_y, out_roller, out_span)
        row += 1
    if status != STATUS_OK or n == n_steps:
        return status, element, row, v0, a0
    t_half = t + half
    t_next = t0 + (n + 1) * dt
    v_half, a_half = profile_speed_accel(t_half, knot_t, knot_v, rounding)
    v0, a0 = profile_speed_accel(t_next, knot_t, knot_v, rounding)
    for j in range(n_y):
        stage[j] = y[j] + half * k1[j]
    line_rhs_at(t_half, v_half, a_half, stage, k2,
        ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so, ALL_PARTS)
    for j in range(n_y):
        stage[j] = y[j] + half * k2[j]
    line_rhs_at(t_half, v_half, a_half, stage, k3,
        ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so, ALL_PARTS)
    for j in range(n_y):
        stage[j] = y[j] + dt * k3[j]
    line_rhs_at(t_next, v0, a0, stage, k4, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so, ALL_PARTS)
    for j in range(n_y):
        y[j] += sixth * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j])
    stop_at_zero_crossing(y, ri, stuck, direction)
    if any_slip:
        whitworth_projection(t_next, dt, y, ri, rp, si, sp, so, ro, slip_mode, events, event_count)
    return status, element, row, v0, a0


def integrate_rk4(
    y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
    out_t, out_y, out_roller, out_span, events, event_count, substeps=1, substeps_held=1, fine_steps=None,
):
    """Integrate ``n_steps`` RK4 steps: the kernel generated for this line's topology
    where there is one (:mod:`webline.kernel.specialise`: adhesion runs, and stick/slip
    and Dwivedula-Pagilla runs with constant capstan limits, which take the general
    step while a roller slips; the same numbers, faster and independent of memory
    placement), else
    :func:`integrate_rk4_general`. Same arguments and result as the latter.

    A new topology's kernel takes 5 to 30 s to compile (once: it is cached on disk),
    so by default only runs of at least ``SPECIALISE_FROM_STEPS`` steps use it.
    ``WEBLINE_KERNEL=general`` or ``=specialised`` in the environment forces one.

    ``substeps > 1`` (lines with Whitworth or SFDR rollers, which the generated kernels
    do not cover): :func:`integrate_rk4_substepped`, ``fine_steps[0]`` receiving the
    number of sub-steps taken."""
    kernel, args = rk4_engine(y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
                              out_t, out_y, out_roller, out_span, events, event_count, substeps, substeps_held,
                              fine_steps)
    return kernel(*args)


def rk4_engine(
    y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
    out_t, out_y, out_roller, out_span, events, event_count, substeps=1, substeps_held=1, fine_steps=None,
):
    """The function :func:`integrate_rk4` calls for these arguments, and its arguments:
    ``kernel(*args)`` is the run (:mod:`webline.kernel.loading` compiles or loads it for
    them before a timed run). A compiled function, or for a generated kernel of a line
    without slip models the plain ``run_rk4`` that calls its two compiled parts (those
    are what to make ready: :func:`webline.kernel.generated.kernel_parts`). Generates the
    topology's kernel source where one is used."""
    if substeps > 1:
        if fine_steps is None:
            fine_steps = np.zeros(1, dtype=np.int64)
        return integrate_rk4_substepped, (y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di,
                                          df, out_t, out_y, out_roller, out_span, events, event_count, substeps,
                                          substeps_held, fine_steps)
    choice = os.environ.get("WEBLINE_KERNEL", "auto")
    kernel = None
    if choice == "specialised" or (choice != "general" and n_steps >= SPECIALISE_FROM_STEPS):
        kernel = specialised_kernel(ri, si, gp, di, y0.shape[0])
    if kernel is None:
        kernel = integrate_rk4_general
    return kernel, (y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
                    out_t, out_y, out_roller, out_span, events, event_count)


# nogil: a run's one long call releases the GIL, so that the command's main thread can
# act on Ctrl-C or SIGTERM while it runs (webline.signals.interruptible).
@numba.njit(cache=True, error_model="numpy", nogil=True)
def integrate_rk4_general(
    y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
    out_t, out_y, out_roller, out_span, events, event_count,
):
    """Integrate ``n_steps`` classical RK4 steps of size ``dt`` from ``(t0, y0)``.

    Every ``save_every`` steps the state and the per-roller / per-span outputs are
    written to the next row of ``out_*`` (row 0 is the initial state). Slip-mode
    changes are appended to ``events`` (time, roller, from, to); ``event_count[0]``
    counts them all, also those beyond the table's length.

    Returns
    -------
    (status, failed_step, element_index, rows_written)
        ``status`` is a ``STATUS_*`` code; on failure the state at the failed step
        is the last row written.
    """
    fine_steps = np.zeros(1, dtype=np.int64)
    return integrate_rk4_substepped(y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
                                    out_t, out_y, out_roller, out_span, events, event_count, 1, 1, fine_steps)


@numba.njit(cache=True, error_model="numpy", inline="always")
def projected_slip_state(ri, slip_mode, stuck):
    """0 while no Whitworth or SFDR roller slips (its last projection moved nothing),
    1 while those that slip are all held at rest by stiction, 2 while one of them turns."""
    state = 0
    for i in range(1, ri.shape[0] - 1):
        model = ri[i, RI_SLIP_MODEL]
        if (model == SLIP_WHITWORTH or model == SLIP_SFDR) and slip_mode[i] != 0:
            if stuck[i] == 0:
                return 2
            state = 1
    return state


@numba.njit(cache=True, error_model="numpy", nogil=True)  # nogil: as integrate_rk4_general
def integrate_rk4_substepped(
    y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
    out_t, out_y, out_roller, out_span, events, event_count, substeps, substeps_held, fine_steps,
):
    """:func:`integrate_rk4_general`, except that a step that starts with a Whitworth or
    SFDR roller slipping is taken as ``substeps`` steps of ``dt / substeps``
    (``substeps_held`` while every such roller is held at rest by stiction).

    Physics-notes 8: one adhering step at a roller slipping at speed s moves its span
    tensions by about EA |s| dt / L before the projection puts them back, an error of
    that order; the accuracy-limited step bounds it where it arises, while the rest of
    the run keeps the stability-limited ``dt`` (:func:`webline.simulate.plan_step`).
    A turning roller integrates that error into its speed; one held at rest does not
    move, and its neighbours' tensions carry a bounded error of the same order, so it
    may take the coarser ``substeps_held``.
    The samples stay on the ``dt`` grid; ``fine_steps[0]`` counts the sub-steps taken.
    """
    n_y = y0.shape[0]
    n_r = ri.shape[0]
    n_s = si.shape[0]
    y = y0.copy()
    stage = np.empty(n_y)
    k1 = np.empty(n_y)
    k2 = np.empty(n_y)
    k3 = np.empty(n_y)
    k4 = np.empty(n_y)
    ro = np.zeros((n_r, N_RO))
    so = np.zeros((n_s, N_SO))
    stuck = np.zeros(n_r, dtype=np.int64)
    direction = np.zeros(n_r)
    slip_mode = np.zeros(n_r, dtype=np.int64)
    half = 0.5 * dt
    sixth = dt / 6.0
    row = 0

    rounding = gp[GP_ROUNDING]
    v0, a0 = profile_speed_accel(t0, knot_t, knot_v, rounding)
    line_rhs_at(t0, v0, a0, y, k1, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so, ALL_PARTS)
    update_friction_modes(t0, y, ri, rp, ro, stuck, direction)
    start_capstan_limits(ro, rp)

    for n in range(n_steps + 1):
        t = t0 + n * dt
        count = 1
        if substeps > 1 and n < n_steps:
            state = projected_slip_state(ri, slip_mode, stuck)
            if state == 2:
                count = substeps
            elif state == 1:
                count = substeps_held
        if count > 1:
            # general_step on the fine grid t + j h: its step index is shifted by
            # ``offset`` (and its grid origin back by offset h) so that only the first
            # sub-step saves, and only when step n is due (n' % (count + 1) == 0
            # exactly for n' = count + 1); -1 as its last step: it never ends the run.
            fine_dt = dt / count
            fine_half = 0.5 * fine_dt
            fine_sixth = fine_dt / 6.0
            offset = count + 1 if n % save_every == 0 else 1
            fine_t0 = t - offset * fine_dt
            for j in range(count):
                status, element, row, v0, a0 = general_step(
                    j + offset, -1, count + 1, fine_t0, fine_dt, fine_half, fine_sixth, t + j * fine_dt, v0, a0,
                    row, y, stage, k1, k2, k3, k4,
                    ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,
                    out_t, out_y, out_roller, out_span, events, event_count)
                if status != STATUS_OK:
                    return status, n, element, row
            fine_steps[0] += count
            continue
        status, element, row, v0, a0 = general_step(
            n, n_steps, save_every, t0, dt, half, sixth, t, v0, a0, row, y, stage, k1, k2, k3, k4,
            ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,
            out_t, out_y, out_roller, out_span, events, event_count)
        if status != STATUS_OK:
            return status, n, element, row
        if n == n_steps:
            break
    return STATUS_OK, n_steps, -1, row
