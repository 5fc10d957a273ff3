"""Engineering units at the file boundary: shop-floor strings in, SI floats out.

Line and scenario files speak the units of the shop floor ("400 fpm", "20 lbf",
"2 pli", "1.5 in", "2 mil", "90 deg"); everything inside webline is SI
(physics-notes section 1). :func:`to_si` is the only door between the two.

pint parses the strings and checks dimensions, but the numbers are not taken from
pint's chain of definitions: pint reaches the pound-force and the foot through
several floating-point steps (1 lbf comes out as 4.4482216152605005 N). Each unit
that a line engineer types is given here its exact definition as a rational number
(:data:`EXACT_SI_FACTORS`). The unit part of a string ("ft/min", "N m s/rad") is
multiplied out exactly with :class:`fractions.Fraction` and rounded to a float once,
then the number is multiplied by it: ``"1.5 in"`` is ``1.5 * 0.0254``, bit for bit
what Python code writing ``1.5 * INCH`` gets, so a line file and the same line in
Python simulate identically. ``"1 fpm"`` is exactly ``0.00508`` m/s and ``"1 lbf"``
exactly ``4.4482216152605`` N (the pound-force: 0.45359237 kg times 9.80665 m/s^2).
Units without an entry fall back on pint's own factor.

pint takes about half a second to import and build its registry, so it is imported
lazily, the first time a string has to be read; bare numbers never touch it.

Conventions
-----------
- A bare number is already SI (m, s, N, kg, rad, ...). Angles: a bare number is
  radians; write ``"90 deg"`` for degrees.
- ``mil`` is a thousandth of an inch (film thickness), not pint's angular mil.
- ``fpm`` / ``FPM`` is foot per minute; ``pli`` / ``PLI`` is pound-force per inch of
  web width.
- A *tension* accepts a force ("20 lbf", "89 N") or a force per width ("2 pli",
  "350 N/m"), which is multiplied by the web width.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Any

from .common_units import EXACT_SI_FACTORS  # the exact SI value of each unit (with their reader)
from .errors import LineDefinitionError, WeblineError

# Exact conversion constants (SI definitions of the units; NIST SP 811, appendix B).
INCH = 0.0254  # m, exact
FOOT = 0.3048  # m, exact
MIL = 25.4e-6  # m, 0.001 in (film thickness)
LBF = 4.4482216152605  # N, exact: 0.45359237 kg * 9.80665 m/s^2
FPM = 0.00508  # m/s, exact: 0.3048 m / 60 s
PLI = LBF / INCH  # N/m, 175.12683524647636...
DEG = math.pi / 180.0  # rad

class UnitError(WeblineError, ValueError):
    """A quantity could not be read, or has the wrong dimension.

    Parameters
    ----------
    where : str
        The field the value belongs to (``"element[3] 'idler 3'.radius"``); may be
        empty when the caller adds the location itself.
    reason : str
        What is wrong and what is expected.
    """

    def __init__(self, where: str, reason: str):
        self.where = where
        self.reason = reason
        super().__init__(f"{where}: {reason}" if where else reason)


@dataclass(frozen=True)
class Dimension:
    """A physical dimension a field may hold.

    Attributes
    ----------
    name : str
        How messages call it ("speed").
    si_unit : str
        The SI unit a bare number is taken in.
    dimensionality : str
        pint dimensionality expression.
    example : str
        A value to suggest in messages.
    """

    name: str
    si_unit: str
    dimensionality: str
    example: str


#: Every dimension a line or scenario field can have.
DIMENSIONS: dict[str, Dimension] = {d.name: d for d in (
    Dimension("length", "m", "[length]", "'1.5 in', '2 mil' or 0.0381"),
    Dimension("speed", "m/s", "[length] / [time]", "'400 fpm' or 2.032"),
    Dimension("acceleration", "m/s^2", "[length] / [time] ** 2", "'20 fpm/s'"),
    Dimension("time", "s", "[time]", "'20 s' or '1 min'"),
    Dimension("force", "N", "[force]", "'20 lbf' or 88.96"),
    Dimension("tension", "N", "[force]", "'20 lbf', '3.3 pli' or 88.96"),
    Dimension("force per width", "N/m", "[force] / [length]", "'2 pli'"),
    Dimension("angle", "rad", "[]", "'90 deg' or 1.5708"),
    Dimension("dimensionless", "-", "[]", "0.25"),
    Dimension("torque", "N m", "[force] * [length]", "'0.05 N m' or '0.4 lbf in'"),
    Dimension("rotational stiffness", "N m/rad", "[force] * [length]", "'10 N m/rad'"),
    Dimension("rotational damping", "N m s/rad", "[force] * [length] * [time]", "'0.01 N m s/rad'"),
    Dimension("inertia", "kg m^2", "[mass] * [length] ** 2", "'3 kg m^2' or '0.05 lb ft^2'"),
    Dimension("mass", "kg", "[mass]", "'4 kg' or '9 lb'"),
    Dimension("density", "kg/m^3", "[mass] / [length] ** 3", "'1390 kg/m^3'"),
    Dimension("modulus", "Pa", "[force] / [length] ** 2", "'4.8 GPa' or '700 kpsi'"),
    Dimension("current", "A", "[current]", "'30 A'"),
    Dimension("torque constant", "N m/A", "[force] * [length] / [current]", "'0.5 N m/A'"),
    Dimension("current per speed", "A/(m/s)", "[current] * [time] / [length]", "'8 A/(m/s)' or '8 A s/m'"),
    Dimension("current per length", "A/m", "[current] / [length]", "'30 A/m'"),
    Dimension("speed per angle", "m/s/rad", "[length] / [time]", "'0.6 m/s/rad'"),
    Dimension("speed per angle time", "m/s^2/rad", "[length] / [time] ** 2", "'0.2 m/s^2/rad'"),
    # tension control (issue 15): a tension loop's gains, trimming a speed or a current
    Dimension("speed per tension", "m/s/N", "[length] / [time] / [force]", "'1e-4 m/s/N' or '0.02 fpm/lbf'"),
    Dimension("speed per tension time", "m/s^2/N", "[length] / [time] ** 2 / [force]", "'5e-4 m/s^2/N'"),
    Dimension("current per tension", "A/N", "[current] / [force]", "'0.05 A/N'"),
    Dimension("current per tension time", "A/(N s)", "[current] / [force] / [time]", "'0.5 A/(N s)'"),
    # slip inputs: a disturbance's torque rate, a Stribeck speed, paper {2}'s b, the air film
    Dimension("torque rate", "N m/s", "[force] * [length] / [time]", "'0.02 N m/s' or '0.2 lbf in/s'"),
    # a band brake's weight rate (a weight that follows a ramp)
    Dimension("force rate", "N/s", "[force] / [time]", "'0.5 N/s' or '0.1 lbf/s'"),
    Dimension("angular speed", "rad/s", "1 / [time]", "'20 rad/s' or '200 rpm'"),
    Dimension("force per speed", "N s/m", "[force] * [time] / [length]", "'2000 N s/m' or '10 lbf/fpm'"),
    Dimension("viscosity", "Pa s", "[force] * [time] / [length] ** 2", "'1.81e-5 Pa s' or '0.0181 cP'"),
    # a linear dancer's cylinder pressure and carriage spring (kinds/linear_dancer.py)
    Dimension("pressure", "Pa", "[force] / [length] ** 2", "'4 bar', '60 psi' or 4e5"),
    Dimension("stiffness", "N/m", "[force] / [length]", "'5000 N/m' or '30 lbf/in'"),
)}


@lru_cache(maxsize=1)
def registry():
    """The pint unit registry with webline's shop-floor units (built once, lazily)."""
    import pint  # slow (about 0.5 s): only when a unit string must be read

    from .cache import pint_cache_dir

    try:  # pint's parsed definitions cached on disk: building the registry takes a fifth of the time
        ureg = pint.UnitRegistry(cache_folder=pint_cache_dir())
    except OSError:  # a cache that cannot be written: parse the definitions every time
        ureg = pint.UnitRegistry()
    ureg.define("fpm = foot / minute = FPM")
    ureg.define("pli = force_pound / inch = PLI")
    return ureg


@lru_cache(maxsize=None)
def _dimensionality(expression: str):
    return registry().get_dimensionality(expression)


# pint's "mil" is an angular mil; on a web line a mil is a thousandth of an inch.
_MIL_TOKEN = re.compile(r"(?<![A-Za-z_])mils?(?![A-Za-z_])")


@lru_cache(maxsize=None)
def _exact_factor(unit_name: str) -> Fraction:
    """Exact SI value of one ``unit_name`` (a pint canonical name, maybe prefixed)."""
    ureg = registry()
    if unit_name in EXACT_SI_FACTORS:
        return EXACT_SI_FACTORS[unit_name]
    for prefix, base, _suffix in ureg.parse_unit_name(unit_name):
        if base in EXACT_SI_FACTORS:
            scale = Fraction(1)
            if prefix:
                scale = Fraction(str(ureg._prefixes[prefix].converter.scale))
            return scale * EXACT_SI_FACTORS[base]
    # Not one of the units engineers type here: take pint's (float) factor.
    return Fraction(ureg.Quantity(1.0, unit_name).to_base_units().magnitude)


def _dimension_name(dimensionality) -> str:
    """A readable name for a pint dimensionality ("a force", "a speed")."""
    for candidate in ("length", "speed", "time", "force", "force per width", "torque", "inertia",
                      "mass", "modulus", "current", "rotational damping", "density", "acceleration",
                      "torque rate", "angular speed", "force per speed", "viscosity"):
        if dimensionality == _dimensionality(DIMENSIONS[candidate].dimensionality):
            return f"a {candidate}"
    if not dimensionality:
        return "dimensionless (an angle or a pure number)"
    return f"of dimension {dimensionality}"


def parse_quantity(text: str) -> tuple[float, Any]:
    """Read a unit string: its SI value and its pint dimensionality.

    Parameters
    ----------
    text : str
        e.g. ``"400 fpm"``, ``"2 mil"``, ``"0.01 N m s/rad"``.

    Raises
    ------
    UnitError
        If pint cannot read it.
    """
    ureg = registry()
    import pint

    cleaned = _MIL_TOKEN.sub("thou", text.strip())
    try:
        quantity = ureg.Quantity(cleaned)
    except (pint.errors.PintError, ValueError, AssertionError, AttributeError, TypeError, SyntaxError) as error:
        detail = str(error) or "not a number followed by a unit"
        raise UnitError("", f"cannot read {text!r} as a quantity ({detail})") from None
    magnitude = quantity.magnitude
    if not isinstance(magnitude, (int, float)) or not math.isfinite(magnitude):
        raise UnitError("", f"{text!r} must be a finite number with a unit")
    return magnitude * _unit_factor(tuple(quantity._units.items())), quantity.dimensionality


@lru_cache(maxsize=None)
def _unit_factor(units: tuple[tuple[str, float], ...]) -> float:
    """SI value of a product of unit powers, exact until one final rounding."""
    factor = Fraction(1)
    for unit_name, exponent in units:
        factor *= _exact_factor(unit_name) ** Fraction(exponent)
    return float(factor)


def to_si(value: Any, dimension: str, where: str = "", *, width: float | None = None) -> float:
    """Convert a file value to an SI float, checking its dimension.

    Parameters
    ----------
    value : float, int or str
        A bare number (taken as SI already: m, s, N, rad, ...) or a string with a
        unit, such as ``"400 fpm"``, ``"1.5 in"``, ``"20 lbf"``, ``"2 pli"``,
        ``"90 deg"``. A string with a number only is SI too.
    dimension : str
        One of :data:`DIMENSIONS` (``"speed"``, ``"tension"``, ...).
    where : str
        The field, for error messages (``"element[3] 'idler 3'.bearing.coulomb"``).
    width : float, optional
        Web width [m]: a ``"tension"`` given per width (pli, N/m) is multiplied by it.

    Returns
    -------
    float
        The value in the SI unit of ``dimension``: the number times the unit's exact
        SI factor rounded to a float.

    Raises
    ------
    UnitError
        For an unreadable value, a wrong dimension (naming the field, the
        dimension given and the one expected) or a non-finite number.

    Examples
    --------
    >>> to_si("400 fpm", "speed")
    2.032
    >>> to_si("20 lbf", "tension")
    88.96443230521
    """
    spec = DIMENSIONS[dimension]
    expected = describe(dimension)
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise UnitError(where, f"expected {expected}; got {value!r}")
    if not isinstance(value, str):
        if not math.isfinite(value):
            raise UnitError(where, f"must be finite; got {value!r}")
        return float(value)
    common = _read_common(value, dimension, width)
    if common is not None:
        return common
    try:
        si, found = parse_quantity(value)
    except UnitError as error:
        raise UnitError(where, f"{error.reason}; expected {expected}") from None
    if not found and not _MIL_TOKEN.search(value) and _is_plain_number(value):
        return float(si)  # a number in quotes: SI, like a bare number
    if found == _dimensionality(spec.dimensionality):
        return float(si)
    if dimension == "tension" and found == _dimensionality("[force] / [length]"):
        if width is None:
            raise UnitError(where, f"{value!r} is a tension per width; the web width is needed to convert it")
        return si * width
    hint = ""
    if spec.dimensionality == "[force]" and found == _dimensionality("[mass]"):
        # "2.245 lb" for a hanging weight: pint's lb is the pound mass
        hint = ("; a weight here is a force: write it in pound-force or newtons, e.g. "
                f"{_as_force(value)!r}, not lb (the pound mass)")
    raise UnitError(where, f"{value!r} is {_dimension_name(found)}, but this field is {expected}{hint}")


def _read_common(text: str, dimension: str, width: float | None) -> float | None:
    """:func:`to_si`'s value of ``text`` read without pint (:mod:`webline.common_units`: the
    same exact factors, bit for bit), when it is made of the common units and has the
    field's dimension; None otherwise, and pint reads it (and words any error)."""
    from . import common_units

    read = common_units.quantity(text)
    if read is None:
        return None
    si, found = read
    if found is None:  # a number in quotes: SI, like a bare number
        return float(si)
    if found == common_units.dimension_of(DIMENSIONS[dimension].dimensionality):
        return float(si)
    if dimension == "tension" and width is not None and found == common_units.dimension_of("[force] / [length]"):
        return si * width
    return None


def _as_force(text: str) -> str:
    """A mass string as the force a user probably meant ("2.245 lb" -> "2.245 lbf", "1 kg" -> "1 kgf").

    Any mass unit other than the kilogram is taken for the pound (a hanging weight in these
    files is given in lbf), so the hint names pound-force.
    """
    number, _, unit = text.strip().partition(" ")
    if unit.strip() in ("kg", "kilogram", "kilograms"):
        return f"{number} kgf"
    return f"{number} lbf"


def describe(dimension: str) -> str:
    """What a field of ``dimension`` expects, for messages ("a speed in m/s, e.g. '400 fpm'")."""
    spec = DIMENSIONS[dimension]
    if dimension == "dimensionless":
        return f"a pure number, e.g. {spec.example}"
    article = "an" if spec.name[0] in "aeiou" else "a"
    return f"{article} {spec.name} (a bare number is in {spec.si_unit}), e.g. {spec.example}"


def _is_plain_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def si_unit(dimension: str) -> str:
    """The SI unit bare numbers of ``dimension`` are read in."""
    return DIMENSIONS[dimension].si_unit


# -- several quantities in one string (command-line options) ------------------------------------

_LEADING_NUMBER = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


def unit_text(text: str) -> str | None:
    """The unit part of a quantity string as written, ``"1.5 in"`` -> ``"in"`` (``""`` for a
    bare number); None for text that does not start with a number. Reads no units (no pint)."""
    match = _LEADING_NUMBER.match(text)
    return None if match is None else text[match.end():].strip()


def to_si_list(text: str, dimension: str, where: str) -> list[float]:
    """``"0, 1.745, 2.245 lbf"`` -> SI floats: bare numbers take the unit of the items that
    have one (SI if none); the items that have one must agree. UnitError otherwise."""
    items = [item.strip() for item in text.split(",") if item.strip()]
    if not items:
        raise UnitError(where, "give a comma-separated list, e.g. '0, 1.745, 2.245 lbf'")
    units = {m.group(1).strip() for item in items if (m := re.match(r"^[-+0-9.eE]+\s*(.*)$", item)) and m.group(1).strip()}
    if len(units) > 1:
        raise UnitError(where, f"give every item in one unit, or the unit on each item ({', '.join(sorted(units))})")
    unit = units.pop() if units else ""
    return [to_si(item if not re.fullmatch(r"[-+0-9.eE]+", item) or not unit else f"{item} {unit}", dimension, where)
            for item in items]


def to_si_range(text: str, dimension: str, where: str, example: str) -> tuple[float, float, float]:
    """``"100 fpm:1500 fpm:50"`` -> (start, stop, step) SI; a bare part takes the others' unit."""
    parts = [part.strip() for part in text.split(":")]
    if len(parts) != 3 or not all(parts):
        raise UnitError(where, f"{text!r} must be START:STOP:STEP, e.g. {example!r}")
    units = [part[match.end():].strip() for part in parts if (match := _LEADING_NUMBER.match(part))]
    unit = next((u for u in units if u), "")
    values = []
    for name, part in zip(("start", "stop", "step"), parts):
        match = _LEADING_NUMBER.match(part)
        if match is not None and not part[match.end():].strip() and unit:
            part = f"{part} {unit}"
        values.append(to_si(part, dimension, f"{where} {name}"))
    return values[0], values[1], values[2]


# -- units of measured data ------------------------------------------------------------------
# Experiment files (spin-down runs, capstan readings) name their units in a column's name
# or an option, from a short closed list: a typo is caught with a suggestion, and a unit
# that needs a radius (a surface speed of a roller) is told apart from an angular one.

#: Time units of measured data, as seconds per unit.
TIME_UNITS: dict[str, float] = {"s": 1.0, "ms": 1e-3, "min": 60.0}

#: Angular speed units, as rad/s per unit.
ANGULAR_SPEED_UNITS: dict[str, float] = {
    "rad/s": 1.0,
    "rpm": 2.0 * math.pi / 60.0,
    "rev/min": 2.0 * math.pi / 60.0,
    "rev/s": 2.0 * math.pi,
    "rps": 2.0 * math.pi,
}

#: Surface (tangential) speed units, as m/s per unit; they need the roller radius.
SURFACE_SPEED_UNITS: dict[str, float] = {
    "m/s": 1.0,
    "m/min": 1.0 / 60.0,
    "fpm": FOOT / 60.0,  # = 0.00508 m/s exactly
    "ft/min": FOOT / 60.0,
    "ft/s": FOOT,
}

#: Length units of measured data (a roller radius), as metres per unit.
LENGTH_UNITS: dict[str, float] = {"m": 1.0, "mm": 1e-3, "in": INCH, "ft": FOOT}

#: Angle units of measured data (a wrap), as radians per unit.
ANGLE_UNITS: dict[str, float] = {"rad": 1.0, "deg": DEG}

_UNIT_IN_NAME = re.compile(r"\[([^\]]+)\]\s*$")


def unit_in_name(column: str) -> str | None:
    """The unit a column's name ends with, ``"speed [FPM]"`` -> ``"FPM"``; None without one."""
    match = _UNIT_IN_NAME.search(str(column))
    return match.group(1).strip() if match else None


def name_without_unit(column: str) -> str:
    """A column's name without its unit, ``"speed [FPM]"`` -> ``"speed"`` (the name if nothing is left)."""
    return _UNIT_IN_NAME.sub("", str(column)).strip() or str(column)


def unit_factor(unit: str, table: dict[str, float], what: str, element: str) -> float:
    """SI per ``unit`` from one of the tables above (case-insensitive).

    Raises :class:`~webline.errors.LineDefinitionError` naming ``element`` and ``what``
    (``"time unit"``) with the accepted units and the closest ones.
    """
    import difflib

    key = str(unit).strip().lower()
    if key in table:
        return table[key]
    close = difflib.get_close_matches(key, list(table), n=3, cutoff=0.5)
    hint = f" (did you mean {', '.join(repr(c) for c in close)}?)" if close else ""
    raise LineDefinitionError(element, what, f"one of {', '.join(table)}{hint}", unit)


__all__ = [
    "ANGLE_UNITS", "ANGULAR_SPEED_UNITS", "DEG", "DIMENSIONS", "Dimension", "EXACT_SI_FACTORS", "FOOT", "FPM", "INCH",
    "LBF", "LENGTH_UNITS", "MIL", "PLI", "SURFACE_SPEED_UNITS", "TIME_UNITS", "UnitError", "describe",
    "name_without_unit", "parse_quantity", "registry", "si_unit", "to_si", "to_si_list", "to_si_range",
    "unit_factor", "unit_in_name", "unit_text",
]
