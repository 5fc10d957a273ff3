"""Tension zones: the runs of spans between the rollers that set the web's speed.

A web line's tension is set zone by zone. A roller that imposes its surface speed on the
web (a driven roller: a lead or pull roll, an S-wrap's roll, a nip) separates the
spans on its two sides: upstream of it the web's tension is set by what happens
upstream, downstream by what happens downstream, as long as the web does not slip on
it. A zone is such a run of spans, from the line's first roller or a speed-setting
roller to the next speed-setting roller or the line's last roller. Idlers, dancer
rollers and load-cell idlers sit inside zones; the unwind and the rewind end them.

In steady running each zone's tension is fixed by one thing (docs/whole-lines.md,
docs/models.md "Tension zones"): a dancer in the zone holds its loading tension; a zone
between two speed-setting rollers takes the steady draw
``1 - t_out/EA = (v_in / v_out) (1 - t_in/EA)`` (physics-notes 7: the unstretched web
flux ``v (1 - e)`` is the same through every span of the zone; ``t_in`` the tension the web
brings into the zone, ``t_out`` the tension of the zone's last span); a zone with a load
cell whose reading trims a bounding roller's speed (``tension_trim``) holds that loop's set
point through its integral action; a zone ending at a torque-controlled wound roll takes
the tension that torque holds, and at a ``winder_tension`` roll the taper T(R) of its
radius. :func:`what_sets` says which, for a line and its scenario.

Used by the per-zone tension plot of a run (:func:`webline.plots.plot_zone_tensions`).
"""

from __future__ import annotations

from dataclasses import dataclass

from .elements import Dancer, Roller, Span, Unwind, WoundRoll
from .line import Line

#: Kinds of roller that set the web's speed and so bound tension zones (``Kind.name``): a
#: driven roller and a nip (its grip holds the web to its surface speed, physics-notes 10).
SPEED_SETTING_KINDS: tuple[str, ...] = ("driven", "nip")


@dataclass(frozen=True)
class TensionZone:
    """One tension zone: spans ``spans`` between the rollers ``upstream`` and ``downstream``.

    Attributes
    ----------
    number : int
        1-based, in web order.
    upstream, downstream : Roller
        The rollers that bound the zone: the line's first roller or a speed-setting
        roller, and the next speed-setting roller or the line's last roller.
    spans : tuple of Span
        The zone's spans in web order.
    rollers : tuple of Roller
        The rollers inside the zone (idlers, dancers, load cells), in web order.
    """

    number: int
    upstream: Roller
    downstream: Roller
    spans: tuple[Span, ...]
    rollers: tuple[Roller, ...]

    @property
    def name(self) -> str:
        """``"zone 2: pull 5 to pull 6"``."""
        return f"zone {self.number}: {self.upstream.name} to {self.downstream.name}"

    @property
    def span_names(self) -> tuple[str, ...]:
        return tuple(span.name for span in self.spans)

    @property
    def dancers(self) -> tuple[Dancer, ...]:
        return tuple(r for r in self.rollers if isinstance(r, Dancer))


def sets_speed(roller: Roller) -> bool:
    """True for a roller that bounds tension zones (:data:`SPEED_SETTING_KINDS`)."""
    return roller.kind in SPEED_SETTING_KINDS


def tension_zones(line: Line) -> tuple[TensionZone, ...]:
    """The line's tension zones in web order; every span belongs to exactly one.

    A line with no speed-setting roller inside it (the EWL: unwind, idlers, dancer, and
    the lead roller at its end) is one zone.
    """
    rollers, spans = line.rollers, line.spans
    zones: list[TensionZone] = []
    first = 0  # roller index where the current zone starts
    for i in range(1, len(rollers)):
        if sets_speed(rollers[i]) or i == len(rollers) - 1:
            # roller n sits between spans n-1 and n (physics-notes 1): the zone holds spans first..i-1
            zones.append(TensionZone(number=len(zones) + 1, upstream=rollers[first], downstream=rollers[i],
                                     spans=tuple(spans[first:i]), rollers=tuple(rollers[first + 1:i])))
            first = i
    return tuple(zones)


def zone_of_span(line: Line, span_name: str) -> TensionZone:
    """The zone that holds the span called ``span_name``."""
    line.element(span_name)  # an unknown name: the line's error, with close matches
    return next(zone for zone in tension_zones(line) if span_name in zone.span_names)


def what_sets(zone: TensionZone, scenario=None) -> str:
    """What sets the zone's tension in steady running, in a few words (the plot's titles).

    Parameters
    ----------
    zone : TensionZone
    scenario : Scenario, optional
        Its controllers say how the bounding rollers are driven; without it the answer
        names the rollers only.
    """
    from .control import (ConstantCurrent, DancerTrim, IdealSpeed, ShaftTorque, SpeedLoop, TensionTrim,
                          TorqueControl, WinderTension)

    if zone.dancers:
        return f"the loading of {zone.dancers[0].name}"
    control = dict(getattr(scenario, "control", {}) or {})
    up, down = control.get(zone.upstream.name), control.get(zone.downstream.name)
    inside = {roller.name for roller in zone.rollers}
    for roller, drive in ((zone.downstream, down), (zone.upstream, up)):
        if isinstance(drive, TensionTrim) and drive.load_cell in inside:
            return f"the load-cell loop of {drive.load_cell} on {roller.name}"
    for roller, drive in ((zone.downstream, down), (zone.upstream, up)):
        if isinstance(drive, WinderTension) and isinstance(roller, WoundRoll):
            law = "taper" if drive.taper or drive.table is not None else "winder"
            trim = f", trimmed by {drive.load_cell}" if drive.direct else ""
            return f"the {law} tension of {roller.name}{trim}"
    torque_kinds = (TorqueControl, ShaftTorque, ConstantCurrent)
    if isinstance(down, torque_kinds) and isinstance(zone.downstream, WoundRoll):
        return f"the torque of {zone.downstream.name}"
    if isinstance(up, torque_kinds) and isinstance(zone.upstream, Unwind):
        return f"the brake torque of {zone.upstream.name}"
    speed_kinds = (SpeedLoop, IdealSpeed, DancerTrim)
    if isinstance(up, speed_kinds) and isinstance(down, speed_kinds):
        ratio_up = getattr(up, "speed_ratio", 1.0)
        ratio_down = getattr(down, "speed_ratio", 1.0)
        return f"the draw {ratio_down:.6g} / {ratio_up:.6g} of {zone.downstream.name} over {zone.upstream.name}"
    if scenario is not None and zone.number == 1 and not isinstance(zone.upstream, Unwind) and up is None:
        return "the tension entering the section"
    return f"{zone.upstream.name} and {zone.downstream.name}"


__all__ = ["SPEED_SETTING_KINDS", "TensionZone", "sets_speed", "tension_zones", "what_sets", "zone_of_span"]
