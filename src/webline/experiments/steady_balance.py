"""The parasitic-torque experiment without simulating: the steady capstan balance of a
band-braked roller at the top speed (physics-notes 4, 6 and 7). It gives the slip-onset
weight, the stop weight and the quasi-steady speed of the ``stick_slip`` model with air
entrainment in milliseconds; the calibration iterates on it and
:func:`webline.experiments.parasitic.simulated_threshold` checks it on full runs."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ..air import AIR_VISCOSITY, combined_roughness
from ..elements import Idler
from ..errors import LineDefinitionError
from ..line import Line
from ..scenario import Scenario
from ..steady import air_film, bearing_torque, traction_capacity, traction_fraction
from ..units import FPM, LBF


@dataclass(frozen=True)
class SteadyThresholds:
    """Thresholds of the steady capstan balance at the top speed (:func:`steady_thresholds`).

    Attributes
    ----------
    slip_weight : float
        Hanging weight [N] above which the roller slips at the top speed.
    stop_weight : float or None
        Weight [N] above which a slipping roller runs down to rest (``stick_slip``);
        None for models without a stop law (Whitworth, SFDR).
    tension_in : float
        Slack-side (incoming span) tension [N] at the top speed, from the line's steady walk.
    speed : float
        Line speed [m/s].
    """

    slip_weight: float
    stop_weight: float | None
    tension_in: float
    speed: float

    def to_dict(self) -> dict:
        return {"slip weight [lbf]": self.slip_weight / LBF,
                "stop weight [lbf]": None if self.stop_weight is None else self.stop_weight / LBF,
                "tension in [N]": self.tension_in, "speed [FPM]": self.speed / FPM}


class _Balance:
    """The braked roller at steady speed (physics-notes 4, 6 and 7).

    Web torque ``R t_in (e^{mu f theta} - 1)`` with ``f`` the OSU traction fraction at
    the film ``h0 = 0.643 R (12 mu_air U / T_w)^(2/3)``, ``U`` the mean of web and
    roller surface speeds, ``T_w`` the mean of the two tensions per width (as the
    kernel); drag ``R W (e^{mu_c theta_c} - 1) + M(omega) + B omega`` (band brake, bearing).
    """

    def __init__(self, line: Line, roller: str, speed: float, tension_in: float,
                 air_viscosity: float, air: bool):
        element = line.element(roller)
        if element.band_brake is None:
            raise LineDefinitionError(roller, "band_brake", "needs a band brake for the steady thresholds")
        if element.cof is None or element.wrap is None:
            raise LineDefinitionError(roller, "cof", "needs a cof and a wrap for the steady thresholds")
        self.element = element
        self.R = element.radius
        self.theta = element.wrap
        self.mu_s = element.cof
        self.mu_k = element.kinetic_cof if element.kinetic_cof is not None else element.cof
        self.brake_factor = element.band_brake.capstan - 1.0
        self.bearing = element.bearing
        self.speed = speed
        self.t_in = tension_in
        self.width = line.web.width
        self.sigma = float(combined_roughness(line.web.roughness, element.roughness) or 0.0) if air else 0.0
        self._film = lambda u, t_mean: float(air_film(self.R, u, t_mean, self.width, air_viscosity=air_viscosity))
        self._fraction = lambda h: float(traction_fraction(h, self.sigma))

    def fraction(self, mean_speed: float, t_mean: float) -> float:
        if self.sigma <= 0.0:
            return 1.0
        return self._fraction(self._film(mean_speed, t_mean))

    def bearing_torque(self, surface_speed: float) -> float:
        return bearing_torque(self.bearing, surface_speed / self.R, at_rest="coulomb")

    def drag(self, weight: float, surface_speed: float) -> float:
        return self.R * weight * self.brake_factor + self.bearing_torque(surface_speed)

    def weight_for(self, torque: float, surface_speed: float) -> float:
        return (torque - self.bearing_torque(surface_speed)) / (self.R * self.brake_factor)

    def stick_capacity(self, weight: float) -> float:
        """Static capacity at the top speed, the film at the stick tensions (fixed point)."""
        capacity = float(traction_capacity(self.R, self.t_in, self.mu_s, self.theta))
        for _ in range(60):
            t_out = self.t_in + self.drag(weight, self.speed) / self.R
            f = self.fraction(self.speed, 0.5 * (self.t_in + t_out))
            new = float(traction_capacity(self.R, self.t_in, self.mu_s * f, self.theta))
            if abs(new - capacity) <= 1e-13 * max(1.0, capacity):
                break
            capacity = new
        return capacity

    def slip_torque(self, roller_speed: float) -> float:
        """Kinetic web torque ``R t_in (k - 1)`` in slip with the roller at ``roller_speed``;
        ``k = e^{mu_k f theta}`` and the film at ``t_mean = t_in (1 + k) / 2`` (fixed point in k)."""
        from scipy.optimize import brentq

        mean_speed = 0.5 * (self.speed + roller_speed)
        top = math.exp(self.mu_k * self.theta)
        if self.sigma <= 0.0:
            return float(traction_capacity(self.R, self.t_in, self.mu_k, self.theta))
        g = lambda k: k - math.exp(self.mu_k * self.theta * self.fraction(mean_speed, 0.5 * self.t_in * (1 + k)))
        k = 1.0 if g(1.0) >= 0 else (top if g(top) <= 0 else brentq(g, 1.0, top, xtol=1e-14))
        return self.R * self.t_in * (k - 1.0)


def slack_side_tension(line: Line, roller: str, speed: float, scenario: Scenario | None = None) -> float:
    """Tension of the roller's incoming span at steady ``speed`` [N], from the audit's walk
    of the line (dancer balance and the idlers' steady tension steps, physics-notes 7),
    without the band brake (it only raises the tensions downstream of the roller).

    A choice the paper leaves open: on a line without a dancer the walk needs a reference
    tension, taken as the scenario's initial tension, else its exit tension (the audit's
    own default, docs/audit.md); with a dancer the dancer's balance sets it.
    """
    from ..audit import audit
    from ..elements import Dancer

    plain = Line(web=line.web, name=line.name, elements=[
        dataclasses.replace(e, band_brake=None) if isinstance(e, Idler) and e.band_brake is not None else e
        for e in line.elements])
    tension = None
    if not any(isinstance(e, Dancer) for e in line.elements) and scenario is not None:
        tension = scenario.initial_tension if scenario.initial_tension is not None else scenario.exit_tension
    point = audit(plain, speed=speed, tension=tension, air=False).points[0]
    found = next(r for r in point.rollers if r.name == roller)
    if found.tension_in is None:
        raise LineDefinitionError(roller, "tension", "the steady walk gives no incoming tension for this roller")
    return float(found.tension_in)


def steady_thresholds(line: Line, roller: str, speed: float, *, model: str = "stick_slip",
                      air: bool = True, tension_in: float | None = None, scenario: Scenario | None = None,
                      air_viscosity: float = AIR_VISCOSITY) -> SteadyThresholds:
    """Slip-onset and stop weights of a band-braked roller from the steady balance at ``speed``.

    * **Slip** (every model: the capstan criterion, paper {13}): the drag
      ``R W (e^{mu_c theta_c} - 1) + M_c + B omega`` reaches the static capacity
      ``R t_in (e^{mu_s f theta} - 1)``, with ``f`` the air film's traction fraction at the
      web speed (``stick_slip`` with air only; Whitworth and SFDR use the dry mu).
    * **Stop** (``stick_slip``): a slipping roller slows while the drag exceeds the kinetic
      torque ``R t_in (e^{mu_k f theta} - 1)``; slowing thins the film (``U`` is the mean of
      web and roller speed), which restores traction. It reaches rest if the drag still
      exceeds the torque with the roller at rest (``U = v / 2``).

    ``t_in`` is the slack-side tension of the steady walk (:func:`slack_side_tension`).
    The roller's band brake supplies mu_c theta_c; its weight is ignored.

    Choices the paper leaves open (docs/experiments.md, section 5): the film tension is
    the mean of ``t_in`` and ``t_out`` (as the kernel's ``stick_slip`` model); slip onset
    uses the static mu (``cof``), the stop the kinetic one (``kinetic_cof``, else ``cof``);
    the bearing torque of a roller at rest is its running Coulomb torque (the roller runs
    down to rest, so not the breakaway torque the audit uses at ``v = 0``); the balance is
    taken at ``speed`` with no acceleration (the ramp's inertia and transients ignored).
    """
    if tension_in is None:
        tension_in = slack_side_tension(line, roller, speed, scenario)
    balance = _Balance(line, roller, speed, tension_in, air_viscosity, air and model == "stick_slip")
    from scipy.optimize import brentq

    # slip: drag(W) = capacity(W) (the film depends on W through t_out: solve for W)
    def onset(weight):
        return balance.drag(weight, speed) - balance.stick_capacity(weight)

    high = max(1.0, balance.weight_for(2.0 * balance.R * tension_in * (math.exp(balance.mu_s * balance.theta) - 1), speed))
    slip_weight = 0.0 if onset(0.0) >= 0 else brentq(onset, 0.0, high, xtol=1e-12, rtol=1e-12)
    stop_weight = None
    if model == "stick_slip":
        stop_weight = max(0.0, balance.weight_for(balance.slip_torque(0.0), 0.0))
        stop_weight = max(stop_weight, slip_weight)  # a roller that never slipped cannot stop
    return SteadyThresholds(slip_weight=float(slip_weight), stop_weight=stop_weight,
                            tension_in=float(tension_in), speed=float(speed))


def steady_slip_speed(line: Line, roller: str, speed: float, weight: float, *, tension_in: float | None = None,
                      scenario: Scenario | None = None, air_viscosity: float = AIR_VISCOSITY) -> float:
    """Quasi-steady surface speed [m/s] of a slipping ``stick_slip`` roller under ``weight``:
    the roller speed at which the kinetic web torque (film at the mean speed) equals the
    drag; ``speed`` if it does not slip, 0 if it stops."""
    from scipy.optimize import brentq

    if tension_in is None:
        tension_in = slack_side_tension(line, roller, speed, scenario)
    balance = _Balance(line, roller, speed, tension_in, air_viscosity, True)
    if balance.drag(weight, speed) <= balance.stick_capacity(weight):
        return float(speed)
    gap = lambda v: balance.slip_torque(v) - balance.drag(weight, v)
    if gap(0.0) <= 0.0:
        return 0.0
    if gap(speed) >= 0.0:
        return float(speed)
    return float(brentq(gap, 0.0, speed, xtol=1e-9))
