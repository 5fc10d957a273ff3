"""The pendulum dancer: a roller on a pivoted arm (paper {8}, {9}, {10})."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import LineDefinitionError
from .checks import _finite, _non_negative, _positive
from .roller import Roller, roller_parts
from .spec import Kind, ResultColumn, quantity, slots


@dataclass(frozen=True, kw_only=True)
class Dancer(Roller):
    """A pendulum dancer: a roller on a pivoted arm (paper {8}, {9}, {10}).

    The arm angle gamma lengthens the incoming span by ``arm_in * sin(gamma)`` and the
    outgoing span by ``arm_out * sin(gamma)``; each tension acts on the arm with the
    moment arm ``dL/dgamma = arm * cos(gamma)``, which keeps the model
    energy-consistent (physics-notes 2; the paper's {8} is the small-angle form).
    The dancer roller's surface speed is measured relative to the arm (it is the
    speed {9} and {10} transport web with); that is what makes the defaults
    ``L_arm +/- R`` consistent: the roller centre's own motion enters through dL/dt.

    Parameters
    ----------
    inertia : float
        Dancer roller inertia about its own shaft [kg m^2].
    arm_length : float
        L_arm, pivot to roller centre [m].
    arm_inertia : float
        J_p, arm plus roller about the pivot [kg m^2].
    pivot_damping : float
        C_p [N m s/rad].
    spring : float
        K_p torsional spring [N m/rad].
    loading_torque : float
        f_q, the loading torque about the pivot [N m]; sets the tension
        ``f_q / (arm_in + arm_out)`` = ``f_q / (2 L_arm)`` at gamma = 0.
    mass : float
        m_p [kg].
    cg_distance : float
        l_cg, pivot to centre of gravity [m]; torque ``+m_p g l_cg sin(gamma)`` as in {8}.
    arm_in, arm_out : float, optional
        dL/dgamma of the incoming and outgoing spans at gamma = 0 [m]; default
        ``L_arm + R`` and ``L_arm - R`` (parallel spans, 180 deg wrap).
    initial_angle : float
        gamma at t = 0 [rad].
    angle_limit : float
        The arm's mechanical stops, +/- [rad]; reaching one stops the run.
    """

    inertia: float = quantity("inertia")
    arm_length: float = quantity("length", file_optional=True)
    arm_inertia: float = quantity("inertia")
    pivot_damping: float = quantity("rotational damping", 0.0)
    spring: float = quantity("rotational stiffness", 0.0)
    loading_torque: float = quantity("torque", file_optional=True)
    mass: float = quantity("mass", 0.0)
    cg_distance: float = quantity("length", 0.0)
    arm_in: float | None = quantity("length", None)
    arm_out: float | None = quantity("length", None)
    initial_angle: float = quantity("angle", 0.0)
    angle_limit: float = quantity("angle", math.radians(30.0))

    kind = "dancer"

    def __post_init__(self) -> None:
        super().__post_init__()
        _positive(self.name, "inertia", self.inertia)
        _positive(self.name, "arm_length", self.arm_length)
        if self.arm_length <= self.radius:
            raise LineDefinitionError(
                self.name, "arm_length", f"must exceed the roller radius ({self.radius} m)", self.arm_length
            )
        _positive(self.name, "arm_inertia", self.arm_inertia)
        for name in ("pivot_damping", "spring", "loading_torque", "mass", "cg_distance"):
            _non_negative(self.name, name, getattr(self, name))
        for name in ("arm_in", "arm_out"):
            value = getattr(self, name)
            if value is not None:
                _finite(self.name, name, value)
        _positive(self.name, "angle_limit", self.angle_limit)
        if not abs(self.initial_angle) < self.angle_limit:
            raise LineDefinitionError(
                self.name, "initial_angle", f"must lie within +/- angle_limit ({self.angle_limit} rad)",
                self.initial_angle,
            )

    @property
    def moment_arm_in(self) -> float:
        """dL/dgamma of the incoming span at gamma = 0 [m]."""
        return self.arm_length + self.radius if self.arm_in is None else self.arm_in

    @property
    def moment_arm_out(self) -> float:
        """dL/dgamma of the outgoing span at gamma = 0 [m]."""
        return self.arm_length - self.radius if self.arm_out is None else self.arm_out

    @property
    def static_tension(self) -> float:
        """Tension that balances the loading torque at gamma = 0 [N] (physics-notes 7)."""
        return self.loading_torque / (self.moment_arm_in + self.moment_arm_out)



DANCER = Kind(
    name="dancer", element=Dancer, code=2, kernel="KIND_DANCER", article="a dancer",
    parts=roller_parts(),
    states=("angular speed", "arm angle", "arm rate"),
    ri=slots(
        ("RI_GAMMA", "state index of the dancer angle, else -1"),
        ("RI_GAMMA_RATE", "state index of the dancer angular rate, else -1"),
    ),
    rp=slots(
        ("RP_ARM_IN", "dancer: dL/dgamma of incoming span at gamma = 0 [m]"),
        ("RP_ARM_OUT", "dancer: dL/dgamma of outgoing span at gamma = 0 [m]"),
        ("RP_ARM_INERTIA", "J_p [kg m^2]"),
        ("RP_PIVOT_DAMPING", "C_p [N m s/rad]"),
        ("RP_SPRING", "K_p [N m/rad]"),
        ("RP_LOADING", "f_q [N m]"),
        ("RP_GRAVITY", "m_p g l_cg [N m]"),
        ("RP_ANGLE_LIMIT", "[rad]"),
    ),
    ro=slots(
        ("RO_SIN_GAMMA", "dancer: sin of the arm angle"),
        ("RO_COS_GAMMA", "dancer: cos of the arm angle"),
    ),
    results=(
        ResultColumn("angle", "rad", "state:RI_GAMMA"),
        ResultColumn("angle rate", "rad/s", "state:RI_GAMMA_RATE"),
    ),
    # file only: the tension the loading torque holds at gamma = 0, and the arm's pivot
    file_fields=(("loading_tension", "tension"), ("pivot", "position")),
)
