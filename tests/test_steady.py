"""webline.steady, the plain-Python physics of a roller in steady motion that the audit,
the parasitic experiment and ``webline check`` share, against the engine's compiled form
of the same equations (webline.kernel.slip, webline.kernel.friction) and closed forms."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from webline import Bearing, Line
from webline.compile import compile_line
from webline.examples.ewl import ewl_line, ewl_startup_scenario
from webline.kernel import layout as K
from webline.kernel.friction import running_friction
from webline.kernel.slip import update_contact_limits
from webline.steady import air_film, bearing_torque, roll_inertia, traction_capacity, traction_fraction


def _ewl_with_air():
    """The EWL with a rough web and idler 9 on the stick_slip model with air entrainment."""
    line = ewl_line()
    web = dataclasses.replace(line.web, roughness=1.0e-6)
    elements = [dataclasses.replace(e, roughness=0.8e-6) if e.name == "idler 9" else e for e in line.elements]
    line = Line(web=web, elements=elements, name=line.name)
    scenario = ewl_startup_scenario(slip_model="stick_slip", air_entrainment=True)
    return line, scenario


@pytest.mark.parametrize("speed", [0.5, 2.032, 3.5, 6.0])  # full traction, partial film (2), traction lost
def test_capacity_with_the_air_film_is_the_kernels(speed):
    """The static traction capacity R t_in (e^{mu f theta} - 1) with f the OSU fraction at
    the film h0 = 0.643 R (12 mu_air U / T_w)^(2/3) (physics-notes 4), T_w the mean tension
    per width as the kernel takes it. Tolerance 1e-12 relative: the kernel folds
    0.643 R (12 mu_air w)^(2/3) into one coefficient and uses exp(x) - 1 where steady uses
    expm1(x), which round differently by a few ulp."""
    line, scenario = _ewl_with_air()
    compiled = compile_line(line, scenario)
    i = line.roller_index("idler 9")
    roller = line.rollers[i]
    t_in, t_out = 88.0, 89.5
    ro = np.zeros((len(line.rollers), K.N_RO))
    ro[i, K.RO_WEB_SPEED] = speed
    ro[i, K.RO_SPEED] = speed
    update_contact_limits(i, t_in, t_out, compiled.rp, ro)
    kernel_capacity = roller.radius * t_in * (ro[i, K.RO_CAPSTAN_NOW_STATIC] - 1.0)

    sigma = math.hypot(1.0e-6, 0.8e-6)
    film = air_film(roller.radius, speed, 0.5 * (t_in + t_out), line.web.width, air_viscosity=scenario.air_viscosity)
    fraction = float(traction_fraction(film, sigma))
    capacity = float(traction_capacity(roller.radius, t_in, roller.cof * fraction, roller.wrap))
    assert float(film) == pytest.approx(ro[i, K.RO_FILM], rel=1e-12)
    assert capacity == pytest.approx(kernel_capacity, rel=1e-12)


def test_the_film_changes_the_capacity_in_the_range_tested():
    """The speeds above cover full traction, a partial film and lost traction, so the
    agreement is not only that of the dry capstan limit."""
    line, scenario = _ewl_with_air()
    roller = line.element("idler 9")
    sigma = math.hypot(1.0e-6, 0.8e-6)
    fractions = [float(traction_fraction(air_film(roller.radius, v, 88.75, line.web.width), sigma))
                 for v in (0.5, 2.032, 3.5, 6.0)]
    assert fractions[0] == 1.0 and 0.0 < fractions[2] < fractions[1] < 1.0 and fractions[3] == 0.0


@pytest.mark.parametrize("omega", [1e-3, 0.7, 5.0, 80.0])  # across the Stribeck speed of 2 rad/s
def test_bearing_torque_is_the_kernels_running_friction_plus_viscous(omega):
    """M(omega) + B omega with the Stribeck curve M_c + (M_s - M_c) e^{-(omega/omega_s)^2}
    (physics-notes 5). Tolerance 1e-14: x**2 against x*x and the order of the additions."""
    bearing = Bearing(viscous=2e-4, coulomb=0.01, static=0.03, stribeck_speed=2.0)
    line = ewl_line()
    elements = [dataclasses.replace(e, bearing=bearing) if e.name == "idler 5" else e for e in line.elements]
    line = Line(web=line.web, elements=elements, name=line.name)
    compiled = compile_line(line, ewl_startup_scenario())
    i = line.roller_index("idler 5")
    kernel = running_friction(i, omega, 1.0, 0.0, 0.0, compiled.ri, compiled.rp) + compiled.rp[i, K.RP_VISCOUS] * omega
    assert bearing_torque(bearing, omega) == pytest.approx(kernel, rel=1e-14)


def test_bearing_torque_at_rest():
    """At rest: the running Coulomb torque (a roller coming to rest), or the breakaway torque
    that opposes a start (the audit at v = 0)."""
    bearing = Bearing(viscous=2e-4, coulomb=0.01, static=0.03, stribeck_speed=2.0)
    assert bearing_torque(bearing, 0.0) == 0.01
    assert bearing_torque(bearing, 0.0, at_rest="breakaway") == 0.03
    with pytest.raises(ValueError, match="at_rest"):
        bearing_torque(bearing, 0.0, at_rest="static")


def test_a_wound_rolls_inertia_is_its_core_motor_and_wound_web():
    """The wound web is a hollow cylinder: J = integral of r^2 dm = pi rho w (R^4 - r_core^4) / 2,
    checked by summing thin shells (midpoint rule, 20,000 shells: relative error ~1e-9)."""
    line = ewl_line()
    unwind = line.rollers[0]
    radii = np.linspace(unwind.core_radius, unwind.radius, 20001)
    middle, dr = 0.5 * (radii[1:] + radii[:-1]), np.diff(radii)
    shells = float(np.sum(2 * math.pi * middle * dr * line.web.width * line.web.density * middle**2))
    motor = unwind.motor.reflected_inertia if unwind.motor is not None else 0.0
    assert roll_inertia(line, unwind) == pytest.approx(unwind.core_inertia + motor + shells, rel=1e-8)
    idler = line.element("idler 2")
    assert roll_inertia(line, idler) == idler.inertia
