"""The slip audit against simulation: a run just below the audit's threshold does not
slip, one just above does (issue 6).

Every case is a small test line, an idler between two speed-prescribed rollers
(roller A -> span 0 -> idler -> span 1 -> roller C), run with the ``stick_slip`` model
(physics-notes 4). Its steady state has the downstream span at the entry tension T0
(both rollers turn at line speed, so the web inventory between them relaxes to the
entering strain), so the audit is told so: ``span_tensions={"span 1": T0}``.

The margin is **2 % either side** of the audit's threshold (speed or acceleration).
Why a simulation can honour it:

- **No step inputs.** A step in speed or acceleration excites the idler rocking on its
  spans (``omega_n^2 = R^2 EA (1/L_0 + 1/L_1) / J``, 170 to 390 rad/s here) and the
  tension overshoots up to twice the step. Every profile here is a linear ramp with
  rounded (constant-jerk) corners of 2 or 3 s, 50 to 200 periods of that mode, so the
  residual oscillation is below about ``2 / (omega_n tau) < 0.6 %`` of the change.
- **Span relaxation.** When the idler's torque changes, its two spans first share the
  tension step at constant combined elongation and relax to the steady state (span 1
  at T0) with time constant ``tau_s = (L_0 + L_1) / v``. While the torque changes at a
  rate ``1 / tau`` (the rounding), the slack-side tension lags by about
  ``(drag / R) (tau_s / tau) L_other / (L_0 + L_1)``. When the slack side is the
  incoming span (drag > 0) the lag raises it (safe: the run just above slips a little
  later); when it is the outgoing span (braking, deceleration) it lowers it, by
  1.9 % of T0 with 1 s rounding from 6 m/s. The deceleration case therefore uses
  3 s rounding from 10 m/s and 0.5 m spans: 0.4 % of T0 (it slips 0.6 % early).
- **Inertia of the ramp.** A ramp to a speed threshold adds ``J a / R`` to the drag;
  the ramps are slow enough (0.1 m/s^2) that the audit's critical speed at the ramp's
  acceleration lies within 1 % of the steady one, and at the target speed the
  acceleration has rounded off to zero.

Each run is a few thousand steps (default step, 5 ms): the whole file takes a few
seconds, most of it compiling.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller
from webline import Bearing, Idler, Line, Scenario, Span, SpeedProfile, simulate
from webline.audit import audit

R = 0.0381  # m: the EWL's 3 in idler
J = 3.5e-3  # kg m^2: about the EWL idler's shell
WRAP = math.pi / 2
MARGIN = 0.02  # either side of the audit's threshold (module docstring)


def idler_line(*, cof: float, viscous: float = 0.0, coulomb: float = 0.0, roughness: float | None = None,
               length: float = 1.0) -> Line:
    """Roller A -> span 0 -> idler -> span 1 -> roller C (speed-prescribed ends)."""
    return Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span 0", length=length),
        Idler(name="idler", radius=R, inertia=J, wrap=WRAP, cof=cof, roughness=roughness,
              bearing=Bearing(viscous=viscous, coulomb=coulomb)),
        Span(name="span 1", length=length), ideal_roller("roller C"),
    ])


def audited_idler(line: Line, tension: float, *, speed: float = 1.0, accel: float = 0.0, air: bool = True):
    result = audit(line, speed=speed, accel=accel, span_tensions={"span 1": tension}, air=air)
    return next(r for r in result.points[0].rollers if r.name == "idler")


def run(line: Line, profile: SpeedProfile, duration: float, tension: float, air: bool = False):
    scenario = Scenario(profile=profile, duration=duration, control=ideal_control(), initial_tension=tension,
                        slip_model="stick_slip", air_entrainment=air, output_interval=0.005)
    return simulate(line, scenario)


def ramp_to(top: float, accel: float, rounding: float = 2.0, hold: float = 5.0):
    """From rest to ``top`` at ``accel``, rounded corners; returns the profile and the run's duration."""
    start = 1.0
    end = start + top / accel
    return SpeedProfile([(start, 0.0), (end, top)], rounding=rounding), end + 0.5 * rounding + hold


# -- (a) bearing drag, paper {18} ----------------------------------------------------------

#: A strongly viscous bearing (synthetic, 1000 times the EWL's) that puts the {18}
#: critical speed at 4 m/s (787 FPM) at 90 N, mu 0.24, 90 deg: B = R^2 f T0 / (4 (1 + f)).
BEARING_TENSION = 90.0
BEARING_COF = 0.24
_F = math.expm1(BEARING_COF * WRAP)
BEARING_VISCOUS = R**2 * _F * BEARING_TENSION / (4.0 * (1.0 + _F))
BEARING_RAMP = 0.1  # m/s^2


def bearing_case():
    line = idler_line(cof=BEARING_COF, viscous=BEARING_VISCOUS)
    critical = audited_idler(line, BEARING_TENSION, air=False).critical_speed_bearing
    during_ramp = audited_idler(line, BEARING_TENSION, accel=BEARING_RAMP, air=False).critical_speed_bearing
    return line, critical, during_ramp


def test_bearing_critical_speed_of_the_test_line_is_18_with_the_upstream_tension_falling():
    """With span 1 at T0 the slack (incoming) side falls as t_0 = T0 - B v / R^2, so
    v_crit = R^2 f T0 / (B (1 + f)) = 4 m/s (exact affine root: 1e-12)."""
    _, critical, during_ramp = bearing_case()
    assert critical == pytest.approx(4.0, rel=1e-12)
    assert 0.99 * critical < during_ramp < critical  # the ramp's inertia J a / R: 0.85 %


@pytest.mark.parametrize("factor", [1 - MARGIN, 1 + MARGIN])
def test_bearing_drag_slips_just_above_the_audit_critical_speed(factor):
    """Ramp at 0.1 m/s^2 to 0.98 or 1.02 times the audit's critical speed, hold 5 s.

    Below: never slips (steady tensions as the audit's to 0.05 %: the last of the span
    relaxation). Above: slips forward (web faster than roller, the drag side), and it
    starts between the audit's critical speed at the ramp's acceleration (inertia makes
    it earlier than the steady v_crit) and the steady v_crit (the span lag makes it later
    than the quasi-steady prediction; module docstring).
    """
    line, critical, during_ramp = bearing_case()
    profile, duration = ramp_to(factor * critical, BEARING_RAMP)
    result = run(line, profile, duration, BEARING_TENSION)
    events = result.slip_events()
    if factor < 1:
        assert not events
        steady = audit(line, speed=factor * critical, span_tensions={"span 1": BEARING_TENSION}, air=False)
        assert result.tension("span 0")[-1] == pytest.approx(steady.points[0].span_tensions[0], rel=5e-4)
    else:
        assert events and events[0]["to"] == 1
        onset = float(profile(events[0]["time [s]"])[0])
        assert during_ramp <= onset <= critical


# -- (b) inertia during a ramp ---------------------------------------------------------------

#: 20 N, mu 0.12 (the paper's cleaned roller), a Coulomb bearing only: the limits do not
#: depend on speed, so a ramp over several m/s tests one acceleration.
INERTIA_TENSION = 20.0
INERTIA_COF = 0.12


def inertia_line():
    return idler_line(cof=INERTIA_COF, coulomb=0.01, length=0.5)


def test_inertia_limits_of_the_test_line_are_the_capstan_closed_forms():
    """Accelerating, the incoming span is slack: R f t_0 = drag with t_0 = T0 - drag / R,
    so drag = R f T0 / (1 + f); braking, the outgoing span (at T0) is: |drag| = R f T0.
    drag = M_c + J a / R. Closed forms of affine equations: 1e-12."""
    f = math.expm1(INERTIA_COF * WRAP)
    r = audited_idler(inertia_line(), INERTIA_TENSION, speed=5.0, air=False)
    assert r.max_acceleration == pytest.approx((R * f * INERTIA_TENSION / (1 + f) - 0.01) * R / J, rel=1e-12)
    assert r.max_deceleration == pytest.approx((R * f * INERTIA_TENSION + 0.01) * R / J, rel=1e-12)


@pytest.mark.parametrize("factor", [1 - MARGIN, 1 + MARGIN])
@pytest.mark.parametrize("direction", ["acceleration", "deceleration"])
def test_inertia_slips_just_above_the_audit_acceleration_limit(direction, factor):
    """Ramps at 0.98 and 1.02 times the audit's largest acceleration (from 4 m/s) and
    deceleration (from 10 m/s), 5 s long with 3 s rounded corners (module docstring).

    Below: never slips. Above: slips once the line's acceleration is within 1 % of the
    limit or past it, the right way round: forward (web faster) when the idler lags the accelerating line,
    backward when it overruns the decelerating one.
    """
    line = inertia_line()
    r = audited_idler(line, INERTIA_TENSION, speed=5.0, air=False)
    limit = r.max_acceleration if direction == "acceleration" else r.max_deceleration
    accel = factor * limit * (1 if direction == "acceleration" else -1)
    start_speed = 4.0 if direction == "acceleration" else 10.0
    ramp_time = 5.0
    profile = SpeedProfile([(2.0, start_speed), (2.0 + ramp_time, start_speed + accel * ramp_time)], rounding=3.0)
    result = run(line, profile, 2.0 + ramp_time + 3.0, INERTIA_TENSION)
    events = result.slip_events()
    if factor < 1:
        assert not events
    else:
        assert events and events[0]["to"] == (1 if direction == "acceleration" else -1)
        line_accel = float(profile.speed_and_acceleration(events[0]["time [s]"])[1][0])
        # past the limit, or within 1 % of it: braking, the span lag lowers the slack side
        # (module docstring), and the deceleration run slips 0.4 % early, in the corner
        assert abs(line_accel) > (1 - MARGIN / 2) * limit


# -- (c) air entrainment -------------------------------------------------------------------

#: A 1 um combined roughness (idler face; the web's not given) with the EWL idler's
#: bearing (M_c 0.01 N m, B 1e-5 N m s/rad) at 90 N: the audit's air critical speed is
#: 3.64 m/s (717 FPM), just below the speed at which the film reaches 3 sigma.
AIR_TENSION = 90.0
AIR_ROUGHNESS = 1e-6
AIR_RAMP = 0.1  # m/s^2: J a / R = 0.009 N m, as much as the Coulomb drag, but only on the ramp


def air_case():
    line = idler_line(cof=0.24, viscous=1e-5, coulomb=0.01, roughness=AIR_ROUGHNESS)
    r = audited_idler(line, AIR_TENSION)
    return line, r


def test_air_critical_speed_of_the_test_line_lies_just_below_traction_lost():
    """The film law puts traction at zero at 3 sigma; the drag needs a few thousandths of
    mu_eff, so v_crit air sits within 1 % below that speed, far below the bearing's.
    The last check pins the value quoted above and in docs/audit.md (3.6474 m/s) to 1 %,
    a guard against a changed film law, not a precision claim (the slip runs below test
    the audit's value itself)."""
    _, r = air_case()
    assert r.traction_fall_speed < r.critical_speed_air < r.traction_lost_speed < 1.01 * r.critical_speed_air
    assert r.critical_speed_bearing > 1e3 * r.critical_speed_air
    assert r.critical_speed_air == pytest.approx(3.64, rel=1e-2)


@pytest.mark.parametrize("factor", [1 - MARGIN, 1 + MARGIN])
def test_air_entrainment_slips_just_above_the_audit_air_critical_speed(factor):
    """Ramp at 0.1 m/s^2 to 0.98 or 1.02 times the audit's air critical speed, hold 5 s,
    with air entrainment in the stick/slip model (the kernel's film and OSU rule).

    Below: never slips. Above: slips forward during the final approach (between the
    audit's critical speed at the ramp's acceleration and the steady one) and then slips
    quasi-steadily: the slowing idler thins its film (U is the mean of web and roller
    speeds) until mu_eff carries its drag again, at U = v_crit, so the idler settles near
    2 v_crit - V (within 0.5 % of V: its viscous drag falls with it, the audit's does not)
    instead of stopping.
    """
    line, r = air_case()
    critical = r.critical_speed_air
    top = factor * critical
    profile, duration = ramp_to(top, AIR_RAMP)
    result = run(line, profile, duration, AIR_TENSION, air=True)
    events = result.slip_events()
    if factor < 1:
        assert not events
        assert result.effective_cof("idler")[-1] > 0  # traction is thinned but present
    else:
        assert events and events[0]["to"] == 1
        onset = float(profile(events[0]["time [s]"])[0])
        during_ramp = audited_idler(line, AIR_TENSION, accel=AIR_RAMP).critical_speed_air
        assert during_ramp <= onset <= critical
        assert np.all(result.slip_mode("idler")[-100:] == 1)  # still slipping at the end of the hold
        assert result.speed("idler")[-1] == pytest.approx(2 * critical - top, abs=5e-3 * top)


# -- the EWL start-up with air entrainment on a smooth idler 9 -------------------------------

#: Idler 9's combined roughness, assumed: Rq 0.5 um is a ground steel face of Ra 0.4 um
#: (ISO 1302 grade N5; Rq = 1.25 Ra for a Gaussian surface), a "smooth" idler. The web's
#: roughness is not given (a PET film's few tens of nm would add under 1 % in quadrature).
#: Not measured: the paper gives no roughness.
SMOOTH_IDLER_ROUGHNESS = 0.5e-6


def smooth_idler_ewl():
    from webline.examples.ewl import ewl_line
    from webline.experiments.calibrate import set_parameter

    return set_parameter(ewl_line(), "idler 9.roughness", SMOOTH_IDLER_ROUGHNESS)


def ewl_short_startup(line: Line, top_speed: float):
    """The EWL start-up shortened: 0 to the top speed in 10 s (2 s rounding), run to 25 s
    (14 s into the hold; the quasi-steady slip settles within 7 s of reaching top speed,
    benchmarks/audit_vs_simulation.py).

    Only idler 9 runs the stick/slip model with air entrainment (the others adhere, and
    have no roughness given); the EWL example's controllers, tensions and step (1e-4 s)."""
    from webline.examples.ewl import ewl_startup_scenario

    profile = SpeedProfile.ramp_hold_stop(top_speed, ramp_time=10.0, hold_time=15.0, stop_time=8.0,
                                          rounding=2.0, start=1.0)
    scenario = ewl_startup_scenario(profile=profile, duration=25.0, slip_models={"idler 9": "stick_slip"},
                                    air_entrainment=True, output_interval=0.01)
    return simulate(line, scenario)


def test_ewl_smooth_idler_loses_more_speed_at_higher_line_speeds():
    """EWL start-ups to 200, 400 and 500 FPM with air entrainment on a smooth idler 9.

    The audit puts idler 9's air critical speed at 255 FPM. At 200 FPM the idler never
    slips (speed loss below 0.01 FPM: the speed loop's ripple). Above it, the idler slips
    during the ramp and settles where the film under the mean of web and roller speeds
    carries its drag again, ``(V + v_9) / 2 = v_crit``: a speed loss
    ``V - v_9 = 2 (V - v_crit)``, 289 FPM at 400 FPM and 489 FPM at 500 FPM (the
    idler nearly stops). Checked to 2 FPM: the slipping idler's viscous drag falls with
    its speed (4 % of its drag), which the audit, at line speed, does not follow.
    The audit's 255.3 FPM is pinned to 0.5 FPM, a guard against a changed film law, not a
    precision claim (the runs test the value itself).
    """
    from webline.examples.ewl import FPM

    line = smooth_idler_ewl()
    losses = {}
    for top_fpm in (200, 400, 500):
        result = ewl_short_startup(line, top_fpm * FPM)
        loss = (result.speed("lead 10")[-1] - result.speed("idler 9")[-1]) / FPM
        slipped = any(e["roller"] == "idler 9" for e in result.slip_events())
        critical = next(r for r in audit(line, speed=top_fpm * FPM).points[0].rollers
                        if r.name == "idler 9").critical_speed_air / FPM
        assert critical == pytest.approx(255.3, abs=0.5)
        if top_fpm < critical:
            assert not slipped and abs(loss) < 0.01
        else:
            assert slipped and loss == pytest.approx(2 * (top_fpm - critical), abs=2.0)
        losses[top_fpm] = loss
    assert losses[200] < losses[400] < losses[500]
