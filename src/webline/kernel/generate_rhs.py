"""The right-hand side of one line topology as Python source (for :mod:`webline.kernel.specialise`).

:func:`emit_rhs` writes the body of :func:`webline.kernel.rhs.line_rhs_at` for a given
topology: which roller is what, which state is where and which span touches a dancer
are resolved at generation time, every intermediate is a local scalar, and every
equation is a call to the same scalar function the general kernel calls
(:mod:`webline.kernel.equations`, :mod:`webline.kernel.friction`), on those scalars.
The parameters it reads are collected (:class:`Source`) and read from the arrays
once, before the time loop.
"""

from __future__ import annotations

from . import layout as K


def _names(prefix: str) -> dict[int, str]:
    return {getattr(K, n): n[len(prefix):] for n in dir(K) if n.startswith(prefix) and not n.startswith("N_")}


_RP = _names("RP_")
_SP = _names("SP_")
_GP = _names("GP_")


class Source:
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


def tensions_around(src: "Source", i: int, ri, si, y) -> tuple[str, str]:
    """integrate.span_tensions_around as source: the spans' tensions (0 while slack,
    physics-notes 10), the section boundaries' at the ends."""
    n_s = si.shape[0]
    t_in = f"span_tension({y(si[i - 1, K.SI_TENSION])})" if i > 0 else src.gp(K.GP_ENTRY_TENSION)
    if i < n_s:
        t_out = f"span_tension({y(si[i, K.SI_TENSION])})"
    elif ri[i, K.RI_KIND] == K.KIND_REWIND:
        t_out = "0.0"
    else:
        t_out = src.gp(K.GP_EXIT_TENSION)
    return t_in, t_out


def coulomb_rollers(ri) -> list[int]:
    """Rollers whose friction modes update_friction_modes decides (the others keep
    stuck = 0, direction = 0 for the whole run)."""
    return [i for i in range(ri.shape[0])
            if ri[i, K.RI_HAS_COULOMB] != 0 and ri[i, K.RI_CONTROL] != K.CTRL_IDEAL]


def emit_rhs(src: Source, ind: int, ri, si, gp, disturbed, y, dy, t, v, a, tag):
    """The body of line_rhs_at for this topology (adhesion): dy[j] named ``dy(j)``.

    ``y(j)`` names state j; friction modes are the scalars ``st{i}`` and ``dr{i}``;
    the net torque excluding Coulomb friction goes to ``tq{i}`` (ro[:, RO_TORQUE]).
    Intermediates carry the suffix ``tag`` so that the copies do not share names.
    """
    e = lambda text: src.emit(ind, text)  # noqa: E731
    n_r, n_s = ri.shape[0], si.shape[0]
    coulomb = set(coulomb_rollers(ri))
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

    # Span strains, lengths and length rates (paper {9}, {10}; physics-notes 2); the web
    # carries max(z, 0) of the virtual tension z and its strain (physics-notes 10).
    for k in range(n_s):
        e(f"TS{k}{tag} = span_tension({y(si[k, K.SI_TENSION])})")
        e(f"E{k}{tag} = span_strain(TS{k}{tag}, {src.sp(k, K.SP_INV_EA)})")
        up, down = si[k, K.SI_DANCER_UP], si[k, K.SI_DANCER_DOWN]
        e(f"LR{k}{tag} = 0.0")
        if up >= 0 or down >= 0:
            e(f"L{k}{tag} = {src.sp(k, K.SP_LENGTH)}")
        if up >= 0 and ri[up, K.RI_KIND] == K.KIND_LINEAR_DANCER:  # a carriage: by guide_out x
            e(f"L{k}{tag}, LR{k}{tag} = carriage_lengthening(L{k}{tag}, LR{k}{tag}, {src.rp(up, K.RP_GUIDE_OUT)}, "
              f"{y(ri[up, K.RI_CARRIAGE])}, {y(ri[up, K.RI_CARRIAGE_RATE])})")
        elif up >= 0:
            e(f"L{k}{tag}, LR{k}{tag} = dancer_lengthening(L{k}{tag}, LR{k}{tag}, {src.rp(up, K.RP_ARM_OUT)}, "
              f"SG{up}{tag}, CG{up}{tag}, {y(ri[up, K.RI_GAMMA_RATE])})")
        if down >= 0 and ri[down, K.RI_KIND] == K.KIND_LINEAR_DANCER:
            e(f"L{k}{tag}, LR{k}{tag} = carriage_lengthening(L{k}{tag}, LR{k}{tag}, {src.rp(down, K.RP_GUIDE_IN)}, "
              f"{y(ri[down, K.RI_CARRIAGE])}, {y(ri[down, K.RI_CARRIAGE_RATE])})")
        elif down >= 0:
            e(f"L{k}{tag}, LR{k}{tag} = dancer_lengthening(L{k}{tag}, LR{k}{tag}, {src.rp(down, K.RP_ARM_IN)}, "
              f"SG{down}{tag}, CG{down}{tag}, {y(ri[down, K.RI_GAMMA_RATE])})")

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
        e(f"Q{i}{tag} = upwind_flux(V{i}{tag}, {strain_up}, {strain_down})")

    # Span tensions, paper {5} / {9} / {10} in flux form, on the virtual tension z: a
    # moving span's (1 - e) L' term takes its own strain z / EA (physics-notes 10); a fixed
    # span's is (1 - e) 0.0 = 0.0 for either strain, so it keeps E (the same numbers).
    for k in range(n_s):
        k_z = si[k, K.SI_TENSION]
        if si[k, K.SI_DANCER_UP] >= 0 or si[k, K.SI_DANCER_DOWN] >= 0:
            e(f"EV{k}{tag} = span_strain({y(k_z)}, {src.sp(k, K.SP_INV_EA)})")
            fluxes = f"{src.sp(k, K.SP_EA)}, Q{k}{tag}, Q{k + 1}{tag}, EV{k}{tag}, LR{k}{tag}"
            put(k_z, f"tension_rate_moving({fluxes}, L{k}{tag})")
        else:
            fluxes = f"{src.sp(k, K.SP_EA)}, Q{k}{tag}, Q{k + 1}{tag}, E{k}{tag}, LR{k}{tag}"
            put(k_z, f"tension_rate({fluxes}, {src.sp(k, K.SP_INV_LENGTH)})")
        if si[k, K.SI_DAMPED] > 0:
            # Kelvin-Voigt: the rollers feel z + d_r dz/dt (physics-notes 10)
            e(f"TS{k}{tag} = kelvin_voigt_tension({y(k_z)}, {dy(k_z)}, {src.sp(k, K.SP_RETARDATION)})")
    put(int(gp[K.GP_INFLOW]), f"Q0{tag}")
    put(int(gp[K.GP_OUTFLOW]), f"Q{n_r - 1}{tag}")

    # Rollers: torques, controllers, the dancer arm (paper {3}, {4}, {6}, {7}, {8}).
    for i in range(n_r):
        kind, control = ri[i, K.RI_KIND], ri[i, K.RI_CONTROL]
        radius = f"R{i}{tag}"
        t_in = f"TS{i - 1}{tag}" if i > 0 else src.gp(K.GP_ENTRY_TENSION)  # what the web carries, >= 0
        if i < n_s:
            t_out = f"TS{i}{tag}"
        elif kind == K.KIND_REWIND:
            t_out = "0.0"
        else:
            t_out = src.gp(K.GP_EXIT_TENSION)
        k_omega = ri[i, K.RI_OMEGA]
        omega = y(k_omega)
        torque = f"T{i}{tag}"
        e(f"{torque} = shaft_torque({radius}, {t_out} - {t_in}, {src.rp(i, K.RP_VISCOUS)}, {omega})")
        # friction.scheduled_loads on this roller's rows: applied torques, brake levels at t
        brake, band = f"BT{i}{tag}", f"BW{i}{tag}"
        e(f"{brake} = 0.0")
        e(f"{band} = 0.0")
        if i in disturbed:
            e("applied = 0.0")
            e("for d in range(di.shape[0]):")
            e(f"    if di[d, {K.DI_ROLLER}] == {i} and in_window({t}, df[d, {K.DF_START}], df[d, {K.DF_END}]):")
            e(f"        level = window_level({t}, df[d, {K.DF_START}], df[d, {K.DF_TORQUE}], df[d, {K.DF_RATE}])")
            e(f"        if di[d, {K.DI_KIND}] == {K.LOAD_TORQUE}:")
            e("            applied += level")
            e(f"        elif di[d, {K.DI_KIND}] == {K.LOAD_FRICTION_BRAKE}:")
            e(f"            {brake} += level")
            e(f"        elif di[d, {K.DI_KIND}] == {K.LOAD_BAND_WEIGHT}:  # (not a linear dancer's actuator rows)")
            e(f"            {band} += level")
            e(f"{torque} += applied")

        def friction_and_acceleration(inverse_inertia):
            # stuck: no acceleration; else the running friction opposes the motion
            if i not in coulomb:
                put(k_omega, f"angular_acceleration({torque}, {inverse_inertia})")
                return
            written.add(k_omega)
            e(f"{dy(k_omega)} = 0.0")
            e(f"if st{i} == 0:")
            e(f"    if dr{i} != 0.0:")
            # friction.running_friction on scalars: the bearing, then the brakes this roller has
            e(f"        friction = bearing_friction({src.rp(i, K.RP_COULOMB)}, {src.rp(i, K.RP_STATIC)}, "
              f"{src.rp(i, K.RP_STRIBECK_SPEED)}, {omega})")
            if ri[i, K.RI_FRICTION_BRAKE] != 0:
                e(f"        friction += {brake}")
            if ri[i, K.RI_BAND_BRAKE] != 0:
                e(f"        friction += {src.rp(i, K.RP_RADIUS)} * band_drag({src.rp(i, K.RP_BRAKE_CAPSTAN)}, dr{i}, "
                  f"{band})")
            e(f"        {torque} -= friction * dr{i}")
            e(f"    {dy(k_omega)} = angular_acceleration({torque}, {inverse_inertia})")

        if control == K.CTRL_NONE:
            e(f"tq{i} = {torque}")
            friction_and_acceleration(src.rp(i, K.RP_INV_INERTIA))
        else:
            speed = f"V{i}{tag}"
            inv_j = f"IJ{i}{tag}"
            e(f"{inv_j} = inverse_inertia({radius}, {src.rp(i, K.RP_WOUND_COEF)}, {src.rp(i, K.RP_INV_INERTIA)}, "
              f"{src.rp(i, K.RP_INERTIA)}, {src.rp(i, K.RP_CORE_RADIUS)})")
            current = f"C{i}{tag}"
            if control in (K.CTRL_SPEED_PI, K.CTRL_DANCER_TRIM):
                e(f"ref = {src.rp(i, K.RP_SPEED_RATIO)} * {v}")
                if control == K.CTRL_DANCER_TRIM:
                    k_trim = ri[i, K.RI_TRIM_INT]
                    # the watched dancer's arm angle or carriage position (compile.py)
                    e(f"angle_error = {src.rp(i, K.RP_TRIM_SETPOINT)} - {y(ri[i, K.RI_TRIM_POSITION])}")
                    e(f"ref = trimmed_reference(ref, {src.rp(i, K.RP_TRIM_KP)}, angle_error, {y(k_trim)})")
                    put(k_trim, f"{src.rp(i, K.RP_TRIM_KI)} * angle_error")
                e(f"error = ref - {speed}")
                e("feedforward = 0.0")
                e(f"if {src.rp(i, K.RP_FEEDFORWARD)} != 0.0:")
                e(f"    feedforward = feedforward_current({src.rp(i, K.RP_SPEED_RATIO)}, {a}, {radius}, {inv_j}, "
                  f"{src.rp(i, K.RP_INV_TORQUE_PER_AMP)})")
                k_int = ri[i, K.RI_SPEED_INT]
                written.add(k_int)
                e(f"{current}, integrate = speed_loop_current({src.rp(i, K.RP_KP)}, {src.rp(i, K.RP_CURRENT_LIMIT)}, "
                  f"error, {y(k_int)}, feedforward)")
                e(f"{dy(k_int)} = {src.rp(i, K.RP_KI)} * error if integrate else 0.0")
            elif control == K.CTRL_TORQUE:
                sense = "-1.0" if kind == K.KIND_UNWIND else "1.0"
                e(f"{current} = held_tension_current({sense}, {src.rp(i, K.RP_HOLD_TENSION)}, {radius}, "
                  f"{src.rp(i, K.RP_INV_TORQUE_PER_AMP)}, {src.rp(i, K.RP_CURRENT_LIMIT)})")
            elif control == K.CTRL_CURRENT:
                e(f"{current} = constant_current({src.rp(i, K.RP_HOLD_TENSION)}, {src.rp(i, K.RP_CURRENT_LIMIT)})")
            elif control in (K.CTRL_TENSION_TRIM, K.CTRL_WINDER_TENSION):  # issue 15 (kernel/tension_control.py)
                emit_tension_control(src, e, put, i, ri, si, y, dy, t, v, a, tag)
            else:
                e(f"{current} = 0.0")
            e(f"{torque} += {src.rp(i, K.RP_TORQUE_PER_AMP)} * {current}")
            if control == K.CTRL_SHAFT_TORQUE:
                e(f"{torque} += {src.rp(i, K.RP_SHAFT_TORQUE)}")
            e(f"tq{i} = {torque}")
            if control == K.CTRL_IDEAL:
                put(k_omega, f"set_speed_acceleration({src.rp(i, K.RP_SPEED_RATIO)}, {a}, {radius})")
            else:
                friction_and_acceleration(inv_j)
            k_radius = ri[i, K.RI_RADIUS]
            if k_radius >= 0:
                # one web thickness per turn: dR/dt = -/+ h v / (2 pi R) (physics-notes 2)
                sense = "-1.0" if kind == K.KIND_UNWIND else "1.0"
                put(k_radius, f"radius_rate({sense}, {src.rp(i, K.RP_RADIUS_RATE)}, {omega})")

        if kind == K.KIND_DANCER:
            gamma, gamma_rate = y(ri[i, K.RI_GAMMA]), y(ri[i, K.RI_GAMMA_RATE])
            put(ri[i, K.RI_GAMMA], gamma_rate)
            # paper {8}, each tension's moment arm equal to dL/dgamma (physics-notes 2)
            arm = ", ".join(src.rp(i, c) for c in (K.RP_PIVOT_DAMPING, K.RP_SPRING, K.RP_LOADING, K.RP_ARM_IN,
                                                  K.RP_ARM_OUT, K.RP_GRAVITY, K.RP_ARM_INERTIA))
            put(ri[i, K.RI_GAMMA_RATE],
                f"arm_acceleration({gamma}, {gamma_rate}, {t_in}, {t_out}, SG{i}{tag}, CG{i}{tag}, {arm})")
        elif kind == K.KIND_LINEAR_DANCER:
            # the carriage (kinds/linear_dancer.py), as rhs.py: the actuator's constant force plus
            # its pressure profile's rows (kernel/actuator.py), then m x'' = F - ...
            position, speed = y(ri[i, K.RI_CARRIAGE]), y(ri[i, K.RI_CARRIAGE_RATE])
            force = f"AF{i}{tag}"
            e(f"{force} = {src.rp(i, K.RP_ACTUATOR_FORCE)}")
            if i in disturbed:
                e(f"{force} += scheduled_actuator_force({i}, {t}, di, df)")
            put(ri[i, K.RI_CARRIAGE], speed)
            carriage = ", ".join(src.rp(i, c) for c in (K.RP_CARRIAGE_DAMPING, K.RP_CARRIAGE_SPRING, K.RP_GUIDE_IN,
                                                       K.RP_GUIDE_OUT, K.RP_CARRIAGE_GRAVITY, K.RP_CARRIAGE_MASS))
            put(ri[i, K.RI_CARRIAGE_RATE],
                f"carriage_acceleration({position}, {speed}, {t_in}, {t_out}, {force}, {carriage})")

        # Tension control (issue 15): a load cell's first-order filter, as rhs.py
        # (tension_control.load_cell_filter on scalars).
        k_filter = ri[i, K.RI_CELL_FILTER]
        if k_filter >= 0:
            cell = ", ".join(src.rp(i, c) for c in (K.RP_COS_IN, K.RP_SIN_IN, K.RP_COS_OUT, K.RP_SIN_OUT,
                                                   K.RP_CELL_AXIS_X, K.RP_CELL_AXIS_Y))
            put(k_filter, f"cell_filter_rate(cell_force({t_in}, {t_out}, {cell}), {y(k_filter)}, "
                          f"{src.rp(i, K.RP_CELL_INV_TAU)})")
    return written


# --- tension control (issue 15; physics-notes 2 and 10) -----------------------------------
# kernel/tension_control.py as source: the same calls of equations/controls.py in the same
# order, on the scalars; the cell a loop reads, the integrators and the computed radius are
# resolved here, the table, taper, feed-forward and anti-windup switches (parameter values)
# stay branches of the generated code.

def _cell_reading(src: Source, j: int, ri, y, tag) -> str:
    """tension_control.load_cell_reading: the filtered force (or the unfiltered one, from the
    tensions the web carries, ``TS``, as the general kernel reads them) over the cell's calibration."""
    k = ri[j, K.RI_CELL_FILTER]
    if k >= 0:
        force = y(k)
    else:
        axes = ", ".join(src.rp(j, c) for c in (K.RP_COS_IN, K.RP_SIN_IN, K.RP_COS_OUT, K.RP_SIN_OUT,
                                               K.RP_CELL_AXIS_X, K.RP_CELL_AXIS_Y))
        force = f"cell_force(TS{j - 1}{tag}, TS{j}{tag}, {axes})"
    return f"({force} * {src.rp(j, K.RP_CELL_INV_CALIBRATION)})"


def _table(src: Source, i: int, x: str) -> str:
    """tension_control._table: roller i's (x, tension) table at x, its columns read once."""
    points = K.RP_TABLE_Y0 - K.RP_TABLE_X0
    xs, ys, n = f"r{i}_table_xs", f"r{i}_table_ys", f"r{i}_table_points"
    src.params[xs] = f"rp[{i}, {K.RP_TABLE_X0}:{K.RP_TABLE_X0 + points}]"
    src.params[ys] = f"rp[{i}, {K.RP_TABLE_Y0}:{K.RP_TABLE_Y0 + points}]"
    src.params[n] = f"int(rp[{i}, {K.RP_TABLE_N}])"
    return f"table_tension({x}, {xs}, {ys}, {n})"


def emit_tension_control(src: Source, e, put, i: int, ri, si, y, dy, t, v, a, tag):
    """tension_control.tension_control_current for roller i: its current into ``C{i}``."""
    p = lambda col: src.rp(i, col)  # noqa: E731
    radius, speed, omega, inv_j, current = f"R{i}{tag}", f"V{i}{tag}", y(ri[i, K.RI_OMEGA]), f"IJ{i}{tag}", f"C{i}{tag}"
    limit = p(K.RP_CURRENT_LIMIT)
    cell = ri[i, K.RI_TENSION_CELL]
    k_trim = ri[i, K.RI_TENSION_INT]
    if ri[i, K.RI_CONTROL] == K.CTRL_TENSION_TRIM:
        # draw control: speed reference ratio * v_line + s (kp e + integral), e = T_set(t) - T_cell
        e(f"error = {p(K.RP_TENSION_SENSE)} * ({_table(src, i, t)} - {_cell_reading(src, cell, ri, y, tag)})")
        e(f"ref = {p(K.RP_SPEED_RATIO)} * {v} + {p(K.RP_TENSION_KP)} * error + {y(k_trim)}")
        e(f"speed_error = ref - {speed}")
        e("feedforward = 0.0")
        e(f"if {p(K.RP_FEEDFORWARD)} != 0.0:")
        e(f"    feedforward = feedforward_current({p(K.RP_SPEED_RATIO)}, {a}, {radius}, {inv_j}, "
          f"{p(K.RP_INV_TORQUE_PER_AMP)})")
        k_int = ri[i, K.RI_SPEED_INT]
        e(f"{current}, integrate = speed_loop_current({p(K.RP_KP)}, {limit}, speed_error, {y(k_int)}, feedforward)")
        put(k_int, f"{p(K.RP_KI)} * speed_error if integrate else 0.0")
        put(k_trim, f"{p(K.RP_TENSION_KI)} * error if trim_integrates({current}, {limit}, error, "
                    f"{p(K.RP_ANTI_WINDUP)}) else 0.0")
        return
    # winder tension: the drive's radius (true, or computed from speeds), T(R), the indirect
    # torque and the direct trim
    k_diameter = ri[i, K.RI_DIAMETER]
    drive_radius, drive_j = radius, f"DJ{i}{tag}"
    if k_diameter >= 0:
        drive_radius = f"DR{i}{tag}"
        e(f"{drive_radius} = {y(k_diameter)}")
        put(k_diameter, f"computed_radius_rate({drive_radius}, {v}, {omega}, {p(K.RP_DIAMETER_INV_TAU)}, "
                        f"{p(K.RP_DIAMETER_HOLD)})")
    e(f"{drive_j} = wound_inertia({drive_radius}, {p(K.RP_WOUND_COEF)}, {p(K.RP_INERTIA)}, {p(K.RP_CORE_RADIUS)})")
    inverse_radius = f"IRW{i}{tag}"  # 1 / R: the taper's and the torque's (one division)
    e(f"{inverse_radius} = 1.0 / {drive_radius}")
    e(f"if {p(K.RP_TABLE_N)} > 0.0:")
    e(f"    set_tension = {_table(src, i, drive_radius)}")
    e("else:")
    e(f"    set_tension = taper_tension({p(K.RP_TAPER_TENSION)}, {p(K.RP_TAPER)}, {p(K.RP_CORE_RADIUS)}, "
      f"{inverse_radius})")
    sense = "-1.0" if ri[i, K.RI_KIND] == K.KIND_UNWIND else "1.0"
    e(f"torque_w = winder_torque({sense}, set_tension, {drive_radius}, {inverse_radius}, {drive_j}, {a}, "
      f"{p(K.RP_VISCOUS)}, {p(K.RP_COULOMB)}, {omega}, {v}, {p(K.RP_RADIUS_RATE)}, {p(K.RP_INERTIA_COMP)}, "
      f"{p(K.RP_FRICTION_COMP)})")
    e(f"feedforward = torque_w * {p(K.RP_INV_TORQUE_PER_AMP)}")
    if cell < 0:
        e(f"{current} = min(max(feedforward, -{limit}), {limit})")
        return
    e(f"error = {sense} * (set_tension - {_cell_reading(src, cell, ri, y, tag)})")
    e(f"{current}, integrate = speed_loop_current({p(K.RP_TENSION_KP)}, {limit}, error, {y(k_trim)}, feedforward)")
    put(k_trim, f"{p(K.RP_TENSION_KI)} * error if integrate or {p(K.RP_ANTI_WINDUP)} == 0.0 else 0.0")
# --- end tension control ---
