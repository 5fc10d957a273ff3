"""What every webline figure shares: a writable matplotlib folder, the figure, a font
fallback for non-Latin element names, the legend outside the data, readable labels.

Figures are made with :class:`matplotlib.figure.Figure` directly, never pyplot: no
global state, no GUI backend, safe in tests, threads and servers. The font fallback is
applied with :func:`matplotlib.rc_context` around the drawing (:func:`fonts`), so a
user's own rcParams are left as they were.
"""

from __future__ import annotations

import contextlib
import functools
import os
import tempfile
from pathlib import Path

#: Fonts with CJK glyphs, tried in order; the first found is the fallback after DejaVu
#: Sans (matplotlib >= 3.6 falls back glyph by glyph along font.family). The first is
#: Debian's fonts-droid-fallback (installed by .ci/run and docs/development.md); the
#: others are what other systems commonly have.
FALLBACK_FONT_FILES = (
    "/usr/share/fonts/truetype/droid/DroidSansFallbackFull.ttf",
    "/usr/share/fonts-droid-fallback/truetype/DroidSansFallback.ttf",
    "/usr/share/fonts/opentype/noto/NotoSansCJK-Regular.ttc",
    "/usr/share/fonts/truetype/wqy/wqy-microhei.ttc",
    "/usr/share/fonts/truetype/wqy/wqy-zenhei.ttc",
    "/System/Library/Fonts/PingFang.ttc",
    "C:/Windows/Fonts/msyh.ttc",
)


def matplotlib_config_dir() -> None:
    """Give matplotlib a writable config/cache folder before it is imported.

    matplotlib writes a font cache under ``MPLCONFIGDIR`` (default ``~/.config``); on a
    read-only home (CI, containers) it warns and falls back slowly. A user's own
    setting is kept.
    """
    if "MPLCONFIGDIR" in os.environ:
        return
    home = Path.home() / ".config" / "matplotlib"
    try:
        home.mkdir(parents=True, exist_ok=True)
        if os.access(home, os.W_OK):
            return
    except OSError:
        pass
    folder = Path(tempfile.gettempdir()) / f"webline-matplotlib-{os.getuid() if hasattr(os, 'getuid') else 'user'}"
    folder.mkdir(parents=True, exist_ok=True)
    os.environ["MPLCONFIGDIR"] = str(folder)


@functools.cache
def fallback_font() -> str | None:
    """The family name of the first CJK fallback font found (registered with matplotlib), or None."""
    matplotlib_config_dir()
    from matplotlib import font_manager

    for file in FALLBACK_FONT_FILES:
        if os.path.isfile(file):
            try:
                font_manager.fontManager.addfont(file)
                return font_manager.FontProperties(fname=file).get_name()
            except (OSError, RuntimeError, ValueError):  # an unreadable font file: try the next
                continue
    return None


@contextlib.contextmanager
def fonts():
    """Draw with DejaVu Sans and, glyph by glyph, the CJK fallback font (if one is installed)."""
    matplotlib_config_dir()
    import matplotlib

    fallback = fallback_font()
    families = ["DejaVu Sans"] + ([fallback] if fallback else [])
    with matplotlib.rc_context({"font.family": families}):
        yield


def with_fonts(function):
    """Decorator: the whole figure is built and saved inside :func:`fonts`."""
    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        with fonts():
            return function(*args, **kwargs)
    return wrapper


def figure(width: float = 9.0, height: float = 5.0, dpi: int = 110):
    """A constrained-layout Figure with the Agg canvas attached."""
    matplotlib_config_dir()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


#: Gap between the axes and a legend right of it [legend font sizes]: beyond the tick
#: labels and label of an SI axis on the right, where the axes has one.
_LEGEND_GAP = 0.6
_LEGEND_GAP_PAST_SECOND_AXIS = 6.5


def legend_outside(ax, **options):
    """The legend right of the axes, outside the data and past a right-hand SI axis
    (constrained layout makes room for it)."""
    gap = _LEGEND_GAP_PAST_SECOND_AXIS if ax.child_axes else _LEGEND_GAP
    options = {"fontsize": "small", "loc": "upper left", "bbox_to_anchor": (1.0, 1.0), "borderaxespad": gap,
               **options}
    return ax.legend(**options)


def readable_parameter(address: str) -> str:
    """A sweep parameter's path as words: ``idler 9.band_brake.weight`` -> ``idler 9: band brake weight``.

    ``profile.`` and ``scenario.`` fields read as the field alone (``top speed``); a
    ``cof`` reads ``COF``.
    """
    element, _, field = address.partition(".")
    words = " ".join(part.replace("_", " ") for part in field.split(".")) if field else ""
    words = " ".join("COF" if w == "cof" else w for w in words.split(" "))
    if not field:
        return element
    if element in ("profile", "scenario"):
        return words
    return f"{element}: {words}"


__all__ = ["FALLBACK_FONT_FILES", "fallback_font", "figure", "fonts", "legend_outside", "matplotlib_config_dir",
           "readable_parameter", "with_fonts"]
