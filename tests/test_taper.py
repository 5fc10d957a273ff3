"""Taper tension at a rewind (issue 15; physics-notes 2 and 10): the winder's indirect
torque control holds the set point T(R) over a whole wind from core to full diameter, the
web inventory stays exact through it, the drive's computed diameter lags the true one as
a first-order filter of a ramp does, and direct control (a load-cell trim) removes the
error an uncompensated friction leaves in indirect control.

The web is thick so that a wind from core to three times the core radius is short (80 m,
20 s at 4 m/s): a 0.5 mm paperboard, 200 mm wide, MD modulus 5 GPa and 700 kg/m^3
(assumed: the order of a folding boxboard's; no check below depends on the values, which
set only how fast the wind goes).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from webline import (
    Bearing, DrivenRoller, IdealSpeed, Line, LoadCellIdler, Motor, Rewind, Scenario, SpeedProfile, Span, Unwind,
    Web, WinderTension, simulate,
)

BOARD = Web(modulus=5e9, width=0.2, thickness=5e-4, density=700.0)
EA = BOARD.modulus * BOARD.width * BOARD.thickness
CORE = 0.04  # m
FULL = 3.0 * CORE  # m: the wind ends at three times the core radius
T0, TAPER = 200.0, 0.5  # N at the core, hyperbolic taper k
SPEED = 4.0  # m/s
#: The surface length a wind from CORE to FULL takes: pi (R^2 - R_core^2) / h (one thickness per turn).
WIND_LENGTH = math.pi * (FULL**2 - CORE**2) / BOARD.thickness
BEARING = Bearing(viscous=5e-3, coulomb=0.2)  # a rewind shaft's drag: N m s/rad, N m (assumed)


def rewind_line(*, cell: bool = False) -> Line:
    feed = DrivenRoller(name="feed", radius=0.1, inertia=0.05, wrap=math.pi)
    rewind = Rewind(name="rewind", radius=CORE, core_radius=CORE, core_inertia=0.05, wrap=math.pi, bearing=BEARING,
                    motor=Motor(torque_constant=1.0, inertia=0.01, gear_ratio=1.0))
    if not cell:
        return Line(web=BOARD, elements=[feed, Span(name="span", length=2.0), rewind])
    return Line(web=BOARD, elements=[feed, Span(name="span", length=1.0),
                                     LoadCellIdler(name="cell", radius=0.05, inertia=2e-3, wrap=1.2, time_constant=0.01),
                                     Span(name="span 2", length=1.0), rewind])


#: 1 m/s, then up to SPEED over 2 s (the inertia compensation works), then at speed: the
#: industrial ramp, its corners rounded over 0.4 s (a corner without rounding is a jump of
#: the acceleration, which rings the roll on its span).
PROFILE = SpeedProfile(points=[(0.0, 1.0), (0.5, 1.0), (2.5, SPEED), (1e3, SPEED)], rounding=0.4)


def wind_scenario(control: WinderTension, duration: float) -> Scenario:
    return Scenario(profile=PROFILE, duration=duration, output_interval=0.01,
                    control={"feed": IdealSpeed(), "rewind": control}, initial_tension=T0)


def _duration() -> float:
    """Time to wind WIND_LENGTH of roll surface from CORE to FULL along PROFILE (the surface
    moves at the line speed to within the strain, 4e-4)."""
    times = np.linspace(0.0, 3.0, 30001)
    speeds = np.array([PROFILE(t)[0] for t in times])
    ramp = float(np.sum(0.5 * (speeds[1:] + speeds[:-1]) * np.diff(times)))
    return 3.0 + (WIND_LENGTH - ramp) / SPEED


def hyperbolic(radius):
    return T0 * (1.0 - TAPER * (1.0 - CORE / radius))


@pytest.fixture(scope="module")
def winds():
    table = [(2 * CORE, T0), (2 * 0.08, 170.0), (2 * FULL, 120.0)]  # by diameter
    return {
        "hyperbolic": simulate(rewind_line(), wind_scenario(WinderTension(tension=T0, taper=TAPER), _duration())),
        "table": simulate(rewind_line(), wind_scenario(WinderTension(taper_diameter_points=table), _duration())),
    }


@pytest.mark.parametrize("form", ["hyperbolic", "table"])
def test_the_rewind_holds_the_taper_over_the_whole_wind(winds, form):
    """|t - T(R)| < 1 % of T(R) at every sample, R from the core to three times it (issue 15).

    The indirect torque T(R) R + J(R) d(v/R)/dt + friction balances the web at T(R) (the
    roll's slowing as it grows at constant surface speed included: J v^2 h / (2 pi R^4) is
    30 N, 15 % of T0, on this board's core at 4 m/s); what is left is the span's transient
    response to the changing set point, fast (the roll on the span's stiffness, ~80 rad/s)."""
    result = winds[form]
    radius = result.columns()["radius rewind [m]"]
    assert radius[0] == pytest.approx(CORE) and radius[-1] == pytest.approx(FULL, rel=2e-3)
    if form == "hyperbolic":
        target = hyperbolic(radius)
    else:
        target = np.interp(radius, [CORE, 0.08, FULL], [T0, 170.0, 120.0])
    tension = result.tension("span")
    assert np.max(np.abs(tension / target - 1.0)) < 0.01
    assert target[-1] < 0.7 * target[0]  # the taper is real: the set point falls by a third


def test_the_web_inventory_is_exact_through_the_wind(winds):
    """Physics-notes 7: L (1 - t/EA) of the span changes by the unstretched web fed in minus
    the web wound on, to rounding (1e-10 of the 80 m moved)."""
    result = winds["hyperbolic"]
    held = 2.0 * (1.0 - result.tension("span") / EA)
    paid = result.state("feed", "web paid out")
    taken = result.state("rewind", "web taken up")
    assert taken[-1] > 75.0
    np.testing.assert_allclose(held - held[0], paid - taken, rtol=0, atol=1e-10 * taken[-1])


def test_the_computed_diameter_lags_as_a_filtered_ramp():
    """R_c = v_line / omega through a first-order filter of time constant tau: on the
    steadily growing radius it lags the true one by tau dR/dt (a first-order filter's lag
    behind a ramp), dR/dt = h omega / (2 pi); and v_line / omega differs from R by the
    strain difference between the feed and the rewind (t/EA ~ 4e-4)."""
    tau = 0.2
    control = WinderTension(tension=T0, taper=TAPER, diameter="computed", diameter_time_constant=tau)
    result = simulate(rewind_line(), wind_scenario(control, 10.0))
    time = result.time
    computed = result.state("rewind", "computed radius")
    radius = result.columns()["radius rewind [m]"]
    omega = result.columns()["angular speed rewind [rad/s]"]
    lag = tau * BOARD.thickness * omega / (2.0 * math.pi)
    settled = time > 2.7 + 5 * tau  # at constant speed, filter transients gone
    np.testing.assert_allclose(computed[settled], (radius - lag)[settled], rtol=1e-3)
    assert np.max(lag[settled]) / radius[settled].min() > 0.01  # the lag is far larger than the tolerance
    # the taper then follows the computed radius, the tension T(R_c) (R_c / R) (the torque uses R_c)
    tension = result.tension("span")
    expected = hyperbolic(computed) * computed / radius
    assert np.max(np.abs(tension[settled] / expected[settled] - 1.0)) < 0.01


def test_direct_control_removes_what_indirect_control_leaves():
    """Without friction compensation the indirect torque leaves the web short by the drag,
    t = T - (B omega + M_c) / R (closed form, quasi-static); the direct control's load-cell
    PI brings it to the set point (integral action)."""
    tension = T0
    indirect = WinderTension(tension=tension, friction_compensation=False)
    # An integral trim only, slow (ki K_m / R ~ 1 /s) beside the roll-on-span resonance
    # (~80 rad/s, lightly damped), which a faster or proportional trim would excite.
    direct = WinderTension(tension=tension, friction_compensation=False, load_cell="cell", ki=0.04)
    runs = {name: simulate(rewind_line(cell=True), wind_scenario(control, 10.0))
            for name, control in (("indirect", indirect), ("direct", direct))}
    end = runs["indirect"].time > 8.0
    result = runs["indirect"]
    radius = result.columns()["radius rewind [m]"]
    omega = result.columns()["angular speed rewind [rad/s]"]
    drag = (BEARING.viscous * omega + BEARING.coulomb) / radius
    assert np.min(drag[end]) > 0.02 * tension  # the drag is a few per cent of the tension
    # 4e-3: the span's tension follows the torque quasi-statically, to its slow set-point changes
    np.testing.assert_allclose(result.tension("span 2")[end], (tension - drag)[end], rtol=4e-3)
    direct_tension = runs["direct"].tension("span 2")
    assert np.max(np.abs(direct_tension[end] / tension - 1.0)) < 2e-3


def test_an_unwind_holds_its_tension_down_to_the_core():
    """Indirect control at an unwind (s = -1, braking): the web holds T within 1 % while the
    roll shrinks from three times the core radius to 1.2 times it (the roll speeding up as
    it shrinks, +J v^2 h / (2 pi R^4), is in the inertia compensation)."""
    tension = 150.0
    unwind = Unwind(name="unwind", radius=FULL, core_radius=CORE, core_inertia=0.05, wrap=math.pi,
                    bearing=BEARING, motor=Motor(torque_constant=1.0, inertia=0.01))
    line = Line(web=BOARD, elements=[unwind, Span(name="span", length=2.0),
                                     DrivenRoller(name="pull", radius=0.1, inertia=0.05, wrap=math.pi)])
    unwound = math.pi * (FULL**2 - (1.2 * CORE) ** 2) / BOARD.thickness
    ramp = _duration() - (WIND_LENGTH / SPEED)  # the time the ramp costs over running at SPEED
    scenario = Scenario(profile=PROFILE, duration=unwound / SPEED + ramp, output_interval=0.01,
                        control={"unwind": WinderTension(tension=tension), "pull": IdealSpeed()},
                        initial_tension=tension, exit_tension=tension)
    result = simulate(line, scenario)
    radius = result.columns()["radius unwind [m]"]
    assert radius[-1] == pytest.approx(1.2 * CORE, rel=5e-3)
    assert np.max(np.abs(result.tension("span") / tension - 1.0)) < 0.01
    # the check has teeth: without the inertia compensation the same run misses by ~10 %
    bare = dataclasses.replace(scenario, control={"unwind": WinderTension(tension=tension, inertia_compensation=False),
                                                  "pull": IdealSpeed()})
    assert np.max(np.abs(simulate(line, bare).tension("span") / tension - 1.0)) > 0.05
