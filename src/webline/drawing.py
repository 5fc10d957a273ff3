"""The drawing of a line's web path (``webline draw``): rollers, wraps, spans, dancer
arms and names, to scale where the file gives roller positions.

Labels are placed so that none overlaps another: each is tried at its natural place
(a roller's name below it, a span's above its middle), then at offsets further out,
and the first place whose box meets no label already placed is kept
(:func:`place_labels`).
"""

from __future__ import annotations

import math
from pathlib import Path

from .elements import Dancer, DrivenRoller, WoundRoll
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
                                 edgecolor="black", linewidth=1.0))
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

    margin = 0.08 * extent
    biggest = max(c.radius for c in layout.circles)
    ax.set_xlim(min(xs) - margin - biggest, max(xs) + margin + biggest)
    if to_scale:
        ax.set_ylim(min(ys) - biggest - margin, max(ys) + biggest + margin)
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


__all__ = ["draw_figure", "draw_line", "place_labels"]
