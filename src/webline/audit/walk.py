"""A line as the audit sees it: per-roller arrays, the sections between driven rollers,
and the walk that gives every span tension from the rollers' steady tension steps
(paper {18}, physics-notes 7)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..air import combined_roughness, effective_friction
from ..elements import STANDARD_GRAVITY, Dancer, Idler, LinearDancer
from ..errors import LineDefinitionError
from ..kinds.nip import NipRoller
from ..line import Line
from ..steady import air_film, capacity_factor



@dataclass(frozen=True)
class _Segment:
    """Spans ``first..last`` (0-based, inclusive) between two isolating rollers."""

    first: int
    last: int
    dancer: int | None  # roller index of the segment's dancer


# -- the linear dancer (kinds/linear_dancer.py): a dancer whose carriage runs along a guide --
#: The rollers that hold their section's tension by a load: the pendulum and the linear dancer.
DANCER_KINDS = (Dancer, LinearDancer)


def dancer_arms(dancer) -> tuple[float, float]:
    """(w_in, w_out) of ``w_in t_in + w_out t_out = (w_in + w_out) t_static``: a pendulum's
    moment arms at gamma = 0 (paper {8}), a linear dancer's guide rates dL/dx (its carriage
    equation at rest, kinds/linear_dancer.py)."""
    if isinstance(dancer, LinearDancer):
        return dancer.guide_in_rate, dancer.guide_out_rate
    return dancer.moment_arm_in, dancer.moment_arm_out


def dancer_static_tension(dancer) -> float:
    """The tension a dancer is loaded for [N]: a pendulum's at gamma = 0; a linear dancer's
    at rest at its initial position, under standard gravity (as compile_linear_dancer.py)."""
    if isinstance(dancer, LinearDancer):
        return dancer.static_tension(STANDARD_GRAVITY)
    return dancer.static_tension
# --


class _LineArrays:
    """What the audit needs of a line, per roller (0-based index i, between spans i-1 and i)."""

    def __init__(self, line: Line, default_cof: float | None, air_viscosity: float):
        self.line = line
        self.rollers = line.rollers
        n = len(self.rollers)
        self.n_spans = len(line.spans)
        self.width = line.web.width
        self.air_viscosity = air_viscosity
        self.radius = np.array([r.radius for r in self.rollers])
        self.wrap = np.array([np.nan if r.wrap is None else r.wrap for r in self.rollers])
        self.cof = np.array([
            (r.cof if r.cof is not None else (default_cof if default_cof is not None else np.nan))
            for r in self.rollers
        ])
        # NaN: no roughness given (neither web nor roller), not assessed for air
        sigmas = [combined_roughness(line.web.roughness, r.roughness) for r in self.rollers]
        self.roughness = np.array([np.nan if sigma is None else sigma for sigma in sigmas], dtype=float)
        self.audited = np.array([
            isinstance(r, (Idler, *DANCER_KINDS)) and 0 < i < n - 1 for i, r in enumerate(self.rollers)
        ])
        self.inertia = np.array([getattr(r, "inertia", 0.0) if self.audited[i] else 0.0
                                 for i, r in enumerate(self.rollers)])
        self.viscous = np.array([r.bearing.viscous for r in self.rollers])
        self.coulomb = np.array([r.bearing.coulomb for r in self.rollers])
        self.breakaway = np.array([r.bearing.breakaway for r in self.rollers])
        self.grip = np.zeros(n)  # a nip's G_s = g mu_s N [N], 0 elsewhere (physics-notes 10)
        for i, r in enumerate(self.rollers):
            if isinstance(r, NipRoller):
                self._nip(i, r, n)
        self.segments = self._segments()

    def _nip(self, i: int, nip: NipRoller, n: int) -> None:
        """A nip: its grip; no air film (the nip presses the air out); a nip without a motor
        is an undriven pair the web must turn (audited like an idler, with both rolls'
        inertia and bearings reflected onto the first roll, kinds/nip.py); one with a motor
        is driven, and isolates two tension zones."""
        self.grip[i] = nip.grip_static
        self.roughness[i] = np.nan
        self.cof[i] = nip.cof
        if nip.motor is None and 0 < i < n - 1:
            bearing = nip.reflected_bearing
            self.audited[i] = True
            self.inertia[i] = nip.total_inertia
            self.viscous[i], self.coulomb[i], self.breakaway[i] = bearing.viscous, bearing.coulomb, bearing.breakaway

    def is_driven_nip(self, i: int) -> bool:
        """A nip with a motor: audited as a driven roller, on the tension step it holds."""
        return isinstance(self.rollers[i], NipRoller) and self.rollers[i].motor is not None

    def _segments(self) -> list[_Segment]:
        segments, first = [], 0
        for i in range(1, len(self.rollers)):
            if not self.audited[i]:  # isolating roller: span i-1 ends a segment
                dancers = [j for j in range(first + 1, i) if isinstance(self.rollers[j], DANCER_KINDS)]
                if len(dancers) > 1:
                    names = ", ".join(repr(self.rollers[j].name) for j in dancers)
                    raise LineDefinitionError(
                        "audit", "line",
                        f"dancers {names} share one section between driven rollers: both cannot hold "
                        "their tension in steady state; audit them in separate lines")
                segments.append(_Segment(first, i - 1, dancers[0] if dancers else None))
                first = i
        return segments

    def drag_parts(self, speed: float, acceleration: float, applied: np.ndarray):
        """Viscous, Coulomb, inertia and applied torques [N m] of every audited roller."""
        audited = self.audited
        viscous = np.where(audited, self.viscous * speed / self.radius, 0.0)  # B omega
        # Running Coulomb torque in motion; the breakaway torque opposes the start at rest. No
        # Stribeck curve (webline.steady.bearing_torque has it): the drag stays affine in v, so
        # the critical speed from bearing drag is exact (see the module docstring).
        coulomb = np.where(audited, self.coulomb if speed > 0 else self.breakaway, 0.0)
        inertia = np.where(audited, self.inertia * acceleration / self.radius, 0.0)  # J a / R
        applied = np.where(audited, applied, 0.0)
        return viscous, coulomb, inertia, applied

    def walk(self, steps: np.ndarray, reference: float | None, dancer_tensions: np.ndarray,
             fixed: Mapping[int, float]) -> np.ndarray:
        """Span tensions from the per-roller steps ``t_out - t_in`` [N] (linear in its inputs).

        Parameters
        ----------
        steps : ndarray
            ``drag / R`` of every audited roller (ignored elsewhere).
        reference : float or None
            Tension of the first span of a segment without a dancer.
        dancer_tensions : ndarray
            The static tension each dancer is loaded for (by roller index).
        fixed : mapping of span index to tension
            Spans whose tension is given.
        """
        tensions = np.full(self.n_spans, np.nan)
        for segment in self.segments:
            given = [k for k in fixed if segment.first <= k <= segment.last]
            if segment.dancer is not None:
                d = segment.dancer
                dancer = self.rollers[d]
                arm_in, arm_out = dancer_arms(dancer)
                # paper {8} at gamma = 0: arm_in t_in + arm_out t_out = (arm_in + arm_out) t_static,
                # with t_out = t_in + step (the dancer roller's own drag)
                tensions[d - 1] = dancer_tensions[d] - arm_out * steps[d] / (arm_in + arm_out)
                tensions[d] = tensions[d - 1] + steps[d]
                start = d - 1
            elif given:
                start = given[0]
                tensions[start] = fixed[start]
            else:
                start = segment.first
                tensions[start] = reference
            for k in range(start, segment.first, -1):  # upstream: roller k sits between spans k-1 and k
                tensions[k - 1] = tensions[k] - steps[k]
            for k in range(start + 1, segment.last + 1):  # downstream
                if np.isnan(tensions[k]):
                    tensions[k] = tensions[k - 1] + steps[k]
        return tensions

    def capacity_factor(self, speed, tension_in, air: bool):
        """``e^{mu_eff theta} - 1``, the film height and mu_eff, for every roller."""
        tension_in = np.asarray(tension_in, dtype=float)
        with np.errstate(invalid="ignore"):
            height = air_film(self.radius, speed, tension_in, self.width, air_viscosity=self.air_viscosity)
        assessed = air & np.isfinite(self.roughness)
        mu_eff = np.where(assessed, effective_friction(self.cof, height, self.roughness), self.cof)
        return capacity_factor(mu_eff, self.wrap), height, mu_eff
