"""What every roller has (:class:`Roller`) and what a wound roll adds (:class:`WoundRoll`),
with the declarations of the parts all rollers share: the shaft, the web contact, air
entrainment and the load on the roller.

Indexing follows the paper (physics-notes section 1): roller ``n`` has incoming span
``n-1`` and outgoing span ``n``; web travels from the unwind (roller 1) downstream.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import LineDefinitionError
from .checks import _finite, _non_negative, _positive
from .parts import BAND_BRAKE, BEARING, FRICTION_BRAKE, MOTOR, Bearing, FrictionBrake, Motor
from .slip_models import NONE as ADHESION
from .spec import Part, ResultColumn, part, quantity, slots, text


@dataclass(frozen=True, kw_only=True)
class Roller:
    """What every roller has: a name, a radius, a wrap and a bearing.

    Parameters
    ----------
    name : str
        Unique element name, used in results (``"speed idler 9 [m/s]"``).
    radius : float
        Roller radius R [m] (for wound rolls, the initial radius).
    wrap : float, optional
        Wrap angle theta_w [rad], in (0, 2 pi). Needed on rollers with spans on
        both sides; ignored at a wound roll.
    angle_in, angle_out : float
        Directions of travel of the incoming and outgoing spans [rad], measured
        counter-clockwise from the +x axis of the line's drawing (the paper's
        theta_in, theta_on of appendix {21}, Figure 16). For a counter-clockwise wrap
        ``angle_out = angle_in + wrap``. Used for the normal (load-cell) force under
        slip; files with roller positions compute them.
    bearing : Bearing
        Bearing friction model.
    cof : float, optional
        Web-roller coefficient of friction (static); used by the slip models.
    kinetic_cof : float, optional
        Kinetic coefficient of friction (defaults to ``cof``).
    roughness : float, optional
        RMS roughness Rq of the roller face [m] (air entrainment). ``None`` (the
        default): not given; ``0``: a perfectly smooth (polished) face.
    cof_decay_speed : float, optional
        Velocity-dependent friction in the ``stick_slip`` model: while slipping the
        COF is ``kinetic_cof + (cof - kinetic_cof) exp(-|slip velocity| / cof_decay_speed)``
        [m/s]; without it the COF in slip is ``kinetic_cof``.
    friction_brake : FrictionBrake, optional
        A shaft brake whose friction torque follows a profile (any kind of roller).
    """

    name: str = text()
    radius: float = quantity("length")
    wrap: float | None = quantity("angle", None)
    angle_in: float = quantity("angle", 0.0)
    angle_out: float = quantity("angle", 0.0)
    bearing: Bearing = part(Bearing, default_factory=Bearing)
    cof: float | None = quantity("dimensionless", None)
    kinetic_cof: float | None = quantity("dimensionless", None)
    roughness: float | None = quantity("length", None)
    cof_decay_speed: float | None = quantity("speed", None)
    friction_brake: FrictionBrake | None = part(FrictionBrake)

    kind = "roller"

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise LineDefinitionError(f"{self.kind}", "name", "must be a non-empty string", self.name)
        _positive(self.name, "radius", self.radius)
        if self.wrap is not None and not (
            math.isfinite(self.wrap) and 0.0 < self.wrap < 2.0 * math.pi
        ):
            raise LineDefinitionError(
                self.name, "wrap", "must be an angle in (0, 2 pi) rad, i.e. (0, 360) deg", self.wrap
            )
        _finite(self.name, "angle_in", self.angle_in)
        _finite(self.name, "angle_out", self.angle_out)
        if self.cof is not None:
            _positive(self.name, "cof", self.cof)
        if self.kinetic_cof is not None:
            _positive(self.name, "kinetic_cof", self.kinetic_cof)
            if self.cof is not None and self.kinetic_cof > self.cof:
                raise LineDefinitionError(
                    self.name, "kinetic_cof", f"must be <= cof ({self.cof})", self.kinetic_cof
                )
        if self.roughness is not None:
            _non_negative(self.name, "roughness", self.roughness)
        if self.cof_decay_speed is not None:
            _positive(self.name, "cof_decay_speed", self.cof_decay_speed)
        if self.friction_brake is not None and not isinstance(self.friction_brake, FrictionBrake):
            raise LineDefinitionError(self.name, "friction_brake", "must be a FrictionBrake", self.friction_brake)



@dataclass(frozen=True, kw_only=True)
class WoundRoll(Roller):
    """Common part of the unwind and the rewind: a roll whose radius is a state.

    Inertia ``J(R) = core_inertia + J_m/GR^2 + (pi/2) rho w (R^4 - R_core^4)``
    (physics-notes section 2). Radius rate ``dR/dt = -/+ h v / (2 pi R)``.

    Parameters
    ----------
    core_radius : float
        Radius of the core [m]; the run stops with an error if the unwind reaches it.
    core_inertia : float
        Core plus spindle inertia [kg m^2].
    motor : Motor, optional
        The roll's drive. A shaft-torque control needs none (the torque is given at
        the shaft); the controls that command a current need one.
    """

    core_radius: float = quantity("length")
    core_inertia: float = quantity("inertia")
    motor: Motor | None = part(Motor)

    def __post_init__(self) -> None:
        super().__post_init__()
        _positive(self.name, "core_radius", self.core_radius)
        _positive(self.name, "core_inertia", self.core_inertia)
        if self.motor is not None and not isinstance(self.motor, Motor):
            raise LineDefinitionError(self.name, "motor", "must be a Motor", self.motor)



SHAFT = Part(
    "shaft", "the roller's rotation: its kind, control, angular speed and inertia",
    ri=slots(
        ("RI_KIND", "KIND_* code"),
        ("RI_CONTROL", "CTRL_* code"),
        ("RI_OMEGA", "state index of the angular speed"),
        ("RI_HAS_COULOMB", "1 if the roller has Coulomb/static friction (stiction logic)"),
    ),
    rp=slots(
        ("RP_RADIUS", "fixed radius, or initial radius of a wound roll [m]"),
        ("RP_INERTIA", "constant part of the inertia [kg m^2]"),
        ("RP_INV_INERTIA", "1 / RP_INERTIA, for rollers of constant inertia"),
        ("RP_SPEED_RATIO", "surface speed reference / line speed (draw); 1 without a speed control"),
    ),
    ro=slots(
        ("RO_SPEED", "surface speed [m/s]"),
        ("RO_WEB_SPEED", "web speed arriving on the roller, from the span it comes from (physics-notes 9) [m/s]"),
        ("RO_RADIUS", "[m]"),
        ("RO_TORQUE", "net torque on the roller excluding Coulomb friction [N m]"),
        ("RO_STUCK", "1 while held by stiction"),
        ("RO_FLUX", "unstretched web flux through the roller [m/s]"),
    ),
    results=(
        ResultColumn("speed", "m/s", "RO_SPEED"),
        ResultColumn("angular speed", "rad/s", "RO_SPEED/RO_RADIUS"),
        ResultColumn("web speed", "m/s", "RO_WEB_SPEED"),
        ResultColumn("stuck", "-", "RO_STUCK"),
    ),
)

WOUND = Part(
    "wound roll", "a roll whose radius is a state (physics-notes 2)",
    ri=slots(("RI_RADIUS", "state index of the radius (wound rolls), else -1"),),
    rp=slots(
        ("RP_WOUND_COEF", "(pi/2) rho w, wound-material inertia coefficient [kg/m^3 * m]"),
        ("RP_CORE_RADIUS", "[m]"),
        ("RP_RADIUS_RATE", "h / (2 pi), times -v/R (unwind) or +v/R (rewind) [m]"),
    ),
    results=(ResultColumn("radius", "m", "RO_RADIUS"),),
)


def _slips(row) -> bool:
    """A slip model other than adhesion is set on the roller."""
    return row.ri("RI_SLIP_MODEL") != ADHESION.code


def _can_slip(row) -> bool:
    """A slip model is set, or the roller has a cof (its slip state is then reported)."""
    return _slips(row) or row.rp("RP_MU_STATIC") > 0


CONTACT = Part(
    "contact", "web-roller friction over the wrap: capstan limits, slip state, span directions",
    ri=slots(
        ("RI_SLIP_MODEL", "SLIP_* code"),
        ("RI_SLIDE", "state index of the sliding distance, else -1"),
        ("RI_ENERGY", "state index of the frictional energy, else -1"),
        ("RI_VARIABLE_COF", "1 if the capstan limits change along the run (air, slip-speed COF)"),
    ),
    rp=slots(
        ("RP_MU_STATIC", "web-roller coefficient of friction (static)"),
        ("RP_MU_KINETIC", "kinetic coefficient of friction"),
        ("RP_WRAP", "wrap angle theta [rad]"),
        ("RP_CAPSTAN_STATIC", "e^{mu_s theta}"),
        ("RP_CAPSTAN_KINETIC", "e^{mu_k theta}"),
        ("RP_COS_IN", "direction of travel of the incoming span (unit vector)"),
        ("RP_SIN_IN", ""),
        ("RP_COS_OUT", "direction of travel of the outgoing span"),
        ("RP_SIN_OUT", ""),
        ("RP_BISECTOR_X", "unit vector along the wrap bisector, (d_out - d_in) / |d_out - d_in|"),
        ("RP_BISECTOR_Y", ""),
        ("RP_COF_DECAY_SPEED", "slip speed over which the COF falls from mu_s to mu_k [m/s]; 0: none"),
    ),
    ro=slots(
        ("RO_WEB_SPEED_OUT", "web speed leaving the roller, into the span it goes to [m/s]"),
        ("RO_SLIP_MODE", "-1 web slower than roller, 0 stick, +1 web faster"),
        ("RO_SLIP_VELOCITY", "web speed arriving minus roller surface speed [m/s]"),
        ("RO_CAPACITY", "traction capacity R (g mu_s N + t_low (e^{mu_s theta} - 1)) [N m]; the grip g mu_s N only "
                        "at a nip (kinds/nip.py), 0 elsewhere"),
        ("RO_MARGIN", "capacity minus the torque the web transmits, R |t_out - t_in| [N m]"),
        ("RO_FRICTION_FORCE", "friction force between web and roller [N]"),
        ("RO_CAPSTAN_NOW_STATIC", "e^{mu_s,eff theta} now (variable-COF rollers)"),
        ("RO_CAPSTAN_NOW_KINETIC", "e^{mu_k,eff theta} now"),
        ("RO_MU_EFF", "effective static COF after air entrainment [-]"),
    ),
    results=(
        ResultColumn("slip mode", "-", "RO_SLIP_MODE", _can_slip),
        ResultColumn("slip velocity", "m/s", "RO_SLIP_VELOCITY", _can_slip),
        ResultColumn("web speed out", "m/s", "RO_WEB_SPEED_OUT", _can_slip),
        ResultColumn("traction capacity", "N m", "RO_CAPACITY", _can_slip),
        ResultColumn("traction margin", "N m", "RO_MARGIN", _can_slip),
        ResultColumn("friction force", "N", "RO_FRICTION_FORCE", _can_slip),
        ResultColumn("capstan limit static", "-", "RO_CAPSTAN_NOW_STATIC", _slips),
        ResultColumn("capstan limit kinetic", "-", "RO_CAPSTAN_NOW_KINETIC", _slips),
    ),
)

AIR = Part(
    "air", "air entrainment under the web (physics-notes 4): film height and the COF it leaves",
    rp=slots(
        ("RP_AIR_FILM_COEF", "air entrainment: h0 = coef (U / t)^(2/3); 0: no air entrainment"),
        ("RP_ROUGHNESS", "combined roughness sigma = sqrt(Rq_web^2 + Rq_roller^2) [m]; 0: perfectly smooth"),
    ),
    ro=slots(("RO_FILM", "air film height h0 [m]"),),
    results=(
        ResultColumn("film height", "m", "RO_FILM", lambda r: r.rp("RP_AIR_FILM_COEF") > 0),
        ResultColumn("effective cof", "-", "RO_MU_EFF", lambda r: r.ri("RI_VARIABLE_COF") == 1),
    ),
)

LOAD = Part(
    "load", "the web's resultant force on a roller with spans on both sides (a load cell's reading)",
    ro=slots(
        ("RO_NORMAL_FORCE", "resultant web force along the wrap bisector [N] (SFDR's F_n)"),
        ("RO_LOAD_X", "resultant web force on the roller, x [N] (load cell)"),
        ("RO_LOAD_Y", "y [N]"),
    ),
    results=(
        ResultColumn("load x", "N", "RO_LOAD_X", lambda r: r.interior),
        ResultColumn("load y", "N", "RO_LOAD_Y", lambda r: r.interior),
        ResultColumn("normal force", "N", "RO_NORMAL_FORCE", lambda r: r.interior),
    ),
)


def roller_parts(*, wound: bool = False, motor: bool = False, band_brake: bool = False) -> tuple[Part, ...]:
    """A roller kind's parts, in the order of its result columns: the shaft and bearing,
    a wound roll's radius, a motor, the web contact, a band brake, then what every roller
    may have (a friction brake, air entrainment, the load on it)."""
    return ((SHAFT, BEARING) + ((WOUND,) if wound else ()) + ((MOTOR,) if motor else ()) + (CONTACT,)
            + ((BAND_BRAKE,) if band_brake else ()) + (FRICTION_BRAKE, AIR, LOAD))
