"""The drawing of a line's web path (``webline draw``): rollers, wraps, spans, dancer
arms, a nip's second roll, a linear dancer's guide and names, to scale where the file
gives roller positions.

Labels are placed so that none overlaps another: each is tried at its natural place
(a roller's name below it, a span's above its middle), then at offsets further out,
and the first place whose box meets no label already placed is kept
(:func:`place_labels`).
"""

from __future__ import annotations

import math
from pathlib import Path

from .elements import Dancer, DrivenRoller, LinearDancer, WoundRoll
from .kinds.nip import NipRoller
from .plot_style import figure, with_fonts

#: Offsets tried for a label that meets another [points]: around its anchor, further out.
_RINGS = (0, 10, 18, 28, 40, 55)
#: Space kept between two labels [points].
_GAP = 3.0
_DIRECTIONS = ((0, -1), (0, 1), (1, 0), (-1, 0), (1, -1), (-1, -1), (1, 1), (-1, 1))


def _overlaps(box, boxes) -> bool:
    return any(box.overlaps(other) for other in boxes)


def place_labels(fig, labels) -> None:
    """Move annotations so that no two label boxes overlap (greedy, in the order given).

    Each annotation keeps its anchor; its offset is tried on rings of growing radius
    (``_RINGS``, eight directions each) and the first place whose box meets no label
    already placed is kept (the last tried if none is free).
    """
    renderer = fig.canvas.get_renderer()
    placed = []
    for label in labels:
        base = tuple(label.xyann)
        box = None
        for ring in _RINGS:
            for dx, dy in (_DIRECTIONS if ring else ((0, 0),)):
                label.xyann = (base[0] + ring * dx, base[1] + ring * dy)
                box = label.get_window_extent(renderer).padded(_GAP * fig.dpi / 72)
                if not _overlaps(box, placed):
                    break
            else:
                continue
            break
        placed.append(box)


@with_fonts
def draw_figure(loaded):
    """The figure of :func:`draw_line` (not saved) and whether it is to scale."""
    return _draw(loaded)


@with_fonts
def draw_line(loaded, path: str | Path) -> tuple[Path, bool]:
    """Draw a line's web path to scale: rollers, wraps, spans, dancer arms, names.

    Parameters
    ----------
    loaded : webline.files.LoadedLine
        A line read from a file. With roller positions the drawing is to scale; with
        span lengths only, it is a schematic: rollers in a row, spans to length.
    path : str or Path
        PNG file to write.

    Returns
    -------
    (Path, bool)
        The file, and whether the drawing is to scale (False: schematic).
    """
    fig, to_scale = _draw(loaded)
    path = Path(path)
    fig.savefig(path)
    return path, to_scale


def _contact(layout, i: int) -> tuple[float, float]:
    """Where the web meets roller ``i``: the end of its incoming span (the start of the
    outgoing one at the first roller)."""
    return layout.spans[i - 1].end if i > 0 else layout.spans[0].start


def _outward(circle, point) -> tuple[float, float]:
    """Unit vector from the circle's centre to ``point`` (up if the point is the centre)."""
    dx, dy = point[0] - circle.centre[0], point[1] - circle.centre[1]
    norm = math.hypot(dx, dy)
    return (0.0, 1.0) if norm == 0.0 else (dx / norm, dy / norm)


def nip_second_roll(layout, i: int, roller: NipRoller) -> tuple[tuple[float, float], float]:
    """Centre and radius of a nip's second roll in the drawing: pressed on the first roll
    through the web where the web enters the nip (the web's thickness neglected), so the
    two circles touch at the contact point."""
    circle = layout.circles[i]
    n = _outward(circle, _contact(layout, i))
    second = roller.second_radius if roller.second_radius is not None else roller.radius
    reach = circle.radius + second
    return (circle.centre[0] + reach * n[0], circle.centre[1] + reach * n[1]), second


def linear_dancer_guide(circle, roller: LinearDancer) -> tuple[tuple[float, float], tuple[float, float]]:
    """The ends of a linear dancer's travel in the drawing: the roller centre at the stops
    ``travel_min`` and ``travel_max`` along the guide's +x (``guide_angle`` from the
    drawing's x axis; a horizontal guide without one). The file's roller position is the
    carriage at x = 0, where the spans have their given lengths (kinds/linear_dancer.py)."""
    angle = roller.guide_angle if roller.guide_angle is not None else 0.0
    ux, uy = math.cos(angle), math.sin(angle)
    cx, cy = circle.centre
    return ((cx + roller.travel_min * ux, cy + roller.travel_min * uy),
            (cx + roller.travel_max * ux, cy + roller.travel_max * uy))


def _draw_nip(ax, layout, i: int, roller: NipRoller, labels) -> None:
    from matplotlib.patches import Circle as CirclePatch

    centre, radius = nip_second_roll(layout, i, roller)
    ax.add_patch(CirclePatch(centre, radius, facecolor="0.85" if roller.second_roll == "together" else "white",
                             edgecolor="black", linewidth=1.0, hatch="//", gid=f"second roll {roller.name}"))
    ax.plot(*centre, marker="+", color="black", markersize=4)
    labels.append(ax.annotate(f"second roll\n({roller.second_roll})", centre, fontsize=7, ha="center",
                              va="bottom", xytext=(0, 8), textcoords="offset points"))


def _draw_guide(ax, circle, roller: LinearDancer, labels) -> None:
    low, high = linear_dancer_guide(circle, roller)
    ax.plot([low[0], high[0]], [low[1], high[1]], color="tab:red", linewidth=3.0, alpha=0.7,
            gid=f"guide {roller.name}")
    # the stops: short bars across the guide, a roller's diameter long
    dx, dy = high[0] - low[0], high[1] - low[1]
    norm = math.hypot(dx, dy)
    px, py = -dy / norm * circle.radius, dx / norm * circle.radius
    for end in (low, high):
        ax.plot([end[0] - px, end[0] + px], [end[1] - py, end[1] + py], color="tab:red", linewidth=2.0,
                gid=f"stop {roller.name}")
    labels.append(ax.annotate(f"guide, stops {roller.travel_min * 1e3:.3g} / {roller.travel_max * 1e3:.3g} mm",
                              high, fontsize=7, color="tab:red", xytext=(4, 4), textcoords="offset points"))


def _draw(loaded):
    """The drawing and whether it is to scale; the labels placed apart (:func:`place_labels`)."""
    from matplotlib.patches import Circle as CirclePatch

    from .geometry import straight_layout

    line = loaded.line
    layout = loaded.layout
    to_scale = layout is not None
    if layout is None:
        layout = straight_layout([r.name for r in line.rollers], [r.radius for r in line.rollers],
                                 [s.length for s in line.spans])
    xs = [c.centre[0] for c in layout.circles]
    ys = [c.centre[1] for c in layout.circles]
    extent = max(max(xs) - min(xs), max(ys) - min(ys), 1e-3)
    aspect = (max(ys) - min(ys) + 0.3 * extent) / (max(xs) - min(xs) + 0.3 * extent) if to_scale else 0.35
    fig = figure(11.0, max(3.0, min(9.0, 11.0 * aspect)))
    ax = fig.add_subplot()
    ax.set_aspect("equal")
    labels = []  # every annotation, placed apart at the end
    web_style = dict(color="tab:blue", linewidth=2.0, solid_capstyle="round")

    for span, element in zip(layout.spans, line.spans):
        ax.plot([span.start[0], span.end[0]], [span.start[1], span.end[1]], **web_style)
        mid = (0.5 * (span.start[0] + span.end[0]), 0.5 * (span.start[1] + span.end[1]))
        labels.append(ax.annotate(f"{element.name}\n{element.length:.3g} m", mid, fontsize=7, color="tab:blue",
                                  ha="center", va="center", xytext=(0, 9), textcoords="offset points"))

    for i, (circle, roller) in enumerate(zip(layout.circles, line.rollers)):
        filled = isinstance(roller, (WoundRoll, DrivenRoller))
        ax.add_patch(CirclePatch(circle.centre, circle.radius, facecolor="0.85" if filled else "white",
                                 edgecolor="black", linewidth=1.0, gid=f"roller {roller.name}"))
        ax.plot(*circle.centre, marker="+", color="black", markersize=4)
        if to_scale and 0 < i < len(layout.circles) - 1:
            # the web on the roller: from where the incoming span arrives to where the next leaves
            arrive = layout.spans[i - 1].end
            start = math.atan2(arrive[1] - circle.centre[1], arrive[0] - circle.centre[0])
            wrap = layout.wraps[i]
            steps = max(8, int(wrap / 0.05))
            angles = [start + circle.sense * wrap * k / steps for k in range(steps + 1)]
            ax.plot([circle.centre[0] + circle.radius * math.cos(a) for a in angles],
                    [circle.centre[1] + circle.radius * math.sin(a) for a in angles], **web_style)
        label = roller.name
        if roller.wrap is not None:
            label += f"\n{math.degrees(roller.wrap):.0f} deg"
        labels.append(ax.annotate(label, circle.centre, fontsize=8, ha="center", va="top",
                                  xytext=(0, -8), textcoords="offset points"))
        if isinstance(roller, Dancer) and to_scale and i in layout.arms:
            pivot = layout.arms[i].pivot
            ax.plot([pivot[0], circle.centre[0]], [pivot[1], circle.centre[1]], color="tab:red", linewidth=3.0)
            ax.plot(*pivot, marker="o", color="tab:red", markersize=6)
            labels.append(ax.annotate("pivot", pivot, fontsize=7, color="tab:red", xytext=(4, 4),
                                      textcoords="offset points"))
        if isinstance(roller, NipRoller):
            _draw_nip(ax, layout, i, roller, labels)
        if isinstance(roller, LinearDancer):
            _draw_guide(ax, circle, roller, labels)

    margin = 0.08 * extent
    biggest = max(c.radius for c in layout.circles)
    ax.set_xlim(min(xs) - margin - biggest, max(xs) + margin + biggest)
    if to_scale:
        low, high = min(ys) - biggest - margin, max(ys) + biggest + margin
        for i, roller in enumerate(line.rollers):  # a second roll may stand above or below the rest
            if isinstance(roller, NipRoller):
                centre, radius = nip_second_roll(layout, i, roller)
                low, high = min(low, centre[1] - radius - margin), max(high, centre[1] + radius + margin)
        ax.set_ylim(low, high)
    else:  # a row of rollers: leave room for the labels above and below
        ax.set_ylim(-0.12 * extent, 0.12 * extent)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.2)
    if to_scale:
        ax.set_title(f"{line.name}: web path to scale")
    else:
        ax.set_title(f"{line.name}: schematic (the file gives span lengths, not roller positions;\n"
                     "rollers drawn in a row, spans to length, wraps not shown)", fontsize=10)
    fig.canvas.draw()  # the layout is settled before the label boxes are measured
    place_labels(fig, labels)
    return fig, to_scale


__all__ = ["draw_figure", "draw_line", "linear_dancer_guide", "nip_second_roll", "place_labels"]
