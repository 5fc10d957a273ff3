"""The common units of line and scenario files, read without pint.

:func:`webline.units.to_si` gives every unit string to pint, which takes a third of a
second to import and load its registry, most of what ``webline check`` spent on units
(docs/performance.md, "Cold start"). The units engineers type in these files are few:
this module reads a string made of them by itself, and gives exactly the value pint's
path gives, or gives up (None) and the caller asks pint.

Exactly, because it is the same arithmetic: :mod:`webline.units` takes each unit's SI
value from its own exact table (``EXACT_SI_FACTORS``, by pint's canonical name, a
prefix's scale on top), multiplies the unit part out in :class:`fractions.Fraction`,
rounds it to a float once and multiplies the number by it. Here each symbol is given
its canonical name (``"in"`` -> ``inch``, ``"kg"`` -> kilo ``gram``) and its dimension,
and :mod:`webline.units` does the same product, rounding and multiplication with them
(this module imports nothing of webline: units.py imports it). ``tests/test_units_common.py``
checks every symbol against pint's own parse (name, prefix scale, dimension) and a few
thousand generated strings against :func:`webline.units.to_si`'s pint path, bit for bit.

What is read: ``<number> <units>``, the number as pint reads it (Python's ``int`` for
an integer, else ``float``), at least one space, then symbols of :data:`SYMBOLS` joined by spaces or
``*`` (product), ``/`` (quotient, left to right, as pint and Python evaluate
``N m s/rad``), an integer power ``^n`` or ``**n`` and parentheses (``A/(m/s)``).
Anything else (another unit, a comma, ``per``, ``squared``, a number inside the
units, a unit without a number) is left to pint, as are all errors: a string this
module does not accept is read, or refused with its message, exactly as before.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction
from functools import lru_cache

_PI = Fraction(math.pi)

#: Exact SI value of one unit, keyed by pint's canonical unit name (webline.units.EXACT_SI_FACTORS,
#: kept here beside its second reader). Prefixes (milli-, kilo-, giga-, ...) are applied exactly on top.
EXACT_SI_FACTORS: dict[str, Fraction] = {
    # length
    "meter": Fraction(1),
    "inch": Fraction("0.0254"),
    "foot": Fraction("0.3048"),
    "yard": Fraction("0.9144"),
    "mile": Fraction("1609.344"),
    "thou": Fraction("0.0000254"),
    "micron": Fraction(1, 10**6),
    # time
    "second": Fraction(1),
    "minute": Fraction(60),
    "hour": Fraction(3600),
    # mass
    "gram": Fraction(1, 1000),
    "pound": Fraction("0.45359237"),
    # force, pressure, energy, power, electrical
    "newton": Fraction(1),
    "force_pound": Fraction("4.4482216152605"),
    "force_kilogram": Fraction("9.80665"),
    "pascal": Fraction(1),
    "pound_force_per_square_inch": Fraction("4.4482216152605") / Fraction("0.0254") ** 2,
    "bar": Fraction(10**5),
    "poise": Fraction(1, 10),  # 1 P = 0.1 Pa s (CGS; "cP" with the prefix applied exactly)
    "joule": Fraction(1),
    "watt": Fraction(1),
    "ampere": Fraction(1),
    "volt": Fraction(1),
    "ohm": Fraction(1),
    # angle (pi is not rational: its float is used, exactly, before the one rounding)
    "radian": Fraction(1),
    "degree": _PI / 180,
    "revolution": 2 * _PI,
    "turn": 2 * _PI,
    "revolutions_per_minute": 2 * _PI / 60,
    "percent": Fraction(1, 100),
    # shop-floor units defined by webline.units.registry
    "fpm": Fraction("0.3048") / 60,
    "pli": Fraction("4.4482216152605") / Fraction("0.0254"),
}


#: A dimension as powers of the base dimensions pint uses for these units.
BASES = ("length", "mass", "time", "current")

_L, _M, _T, _I = ((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1))
_NONE = (0, 0, 0, 0)


def _dims(length: int = 0, mass: int = 0, time: int = 0, current: int = 0) -> tuple[int, int, int, int]:
    return (length, mass, time, current)


_FORCE = _dims(1, 1, -2)
_PRESSURE = _dims(-1, 1, -2)

#: The scale of each SI prefix as pint writes it (``str`` of pint's float, read exactly,
#: as webline.units._exact_factor reads it).
PREFIX_SCALES: dict[str, Fraction] = {
    "": Fraction(1), "micro": Fraction("1e-06"), "milli": Fraction("0.001"), "centi": Fraction("0.01"),
    "kilo": Fraction("1000"), "mega": Fraction("1000000"), "giga": Fraction("1000000000"),
}

#: Each symbol read here: (pint's prefix, pint's canonical base name, dimension). The
#: base names are keys of webline.units.EXACT_SI_FACTORS; ``mil`` is the thousandth of
#: an inch (``thou``), as webline.units reads it (not pint's angular mil).
SYMBOLS: dict[str, tuple[str, str, tuple[int, int, int, int]]] = {
    # length
    "m": ("", "meter", _L), "mm": ("milli", "meter", _L), "cm": ("centi", "meter", _L),
    "um": ("micro", "meter", _L), "km": ("kilo", "meter", _L), "micron": ("", "micron", _L),
    "in": ("", "inch", _L), "inch": ("", "inch", _L), "ft": ("", "foot", _L), "yd": ("", "yard", _L),
    "mil": ("", "thou", _L), "mils": ("", "thou", _L), "thou": ("", "thou", _L),
    # time
    "s": ("", "second", _T), "ms": ("milli", "second", _T), "min": ("", "minute", _T),
    "h": ("", "hour", _T), "hr": ("", "hour", _T),
    # mass
    "kg": ("kilo", "gram", _M), "g": ("", "gram", _M), "lb": ("", "pound", _M),
    # force
    "N": ("", "newton", _FORCE), "kN": ("kilo", "newton", _FORCE), "mN": ("milli", "newton", _FORCE),
    "lbf": ("", "force_pound", _FORCE), "kgf": ("", "force_kilogram", _FORCE),
    # pressure, modulus
    "Pa": ("", "pascal", _PRESSURE), "kPa": ("kilo", "pascal", _PRESSURE), "MPa": ("mega", "pascal", _PRESSURE),
    "GPa": ("giga", "pascal", _PRESSURE), "psi": ("", "pound_force_per_square_inch", _PRESSURE),
    "kpsi": ("kilo", "pound_force_per_square_inch", _PRESSURE), "bar": ("", "bar", _PRESSURE),
    # viscosity (the air film)
    "cP": ("centi", "poise", _dims(-1, 1, -1)), "P": ("", "poise", _dims(-1, 1, -1)),
    # angle, ratio (dimensionless in pint)
    "rad": ("", "radian", _NONE), "deg": ("", "degree", _NONE), "degree": ("", "degree", _NONE),
    "percent": ("", "percent", _NONE), "rpm": ("", "revolutions_per_minute", _dims(time=-1)),
    # electrical, energy, power
    "A": ("", "ampere", _I), "mA": ("milli", "ampere", _I), "V": ("", "volt", _dims(2, 1, -3, -1)),
    "ohm": ("", "ohm", _dims(2, 1, -3, -2)), "J": ("", "joule", _dims(2, 1, -2)), "W": ("", "watt", _dims(2, 1, -3)),
    "kW": ("kilo", "watt", _dims(2, 1, -3)),
    # shop-floor units defined by webline.units.registry
    "fpm": ("", "fpm", _dims(1, 0, -1)), "FPM": ("", "fpm", _dims(1, 0, -1)),
    "pli": ("", "pli", _dims(0, 1, -2)), "PLI": ("", "pli", _dims(0, 1, -2)),
}

#: The number: what Python's float reads, without underscores, inf or nan.
_NUMBER = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)(?:\s+(.*?))?\s*")
_INTEGER = re.compile(r"[-+]?\d+")
_TOKEN = re.compile(r"\s*(?:(\*\*|\^|\*|/|\(|\))|([A-Za-z]+)|(\d+))")


class _GiveUp(Exception):
    """The string is not made of the symbols and operators read here: pint reads it."""


def _tokens(text: str) -> list[tuple[str, str]]:
    out, at = [], 0
    while at < len(text):
        match = _TOKEN.match(text, at)
        if match is None:
            raise _GiveUp
        operator, name, integer = match.groups()
        out.append(("op", operator) if operator else ("name", name) if name else ("int", integer))
        at = match.end()
    return out


class _Product:
    """Recursive descent over ``factor (('*' | '/' | juxtaposition) factor)*`` with
    ``factor = atom [('^' | '**') integer]`` and ``atom = symbol | '(' product ')'``:
    pint's precedence for these operators (power first, then product and quotient left
    to right; a space between two units is a product)."""

    def __init__(self, tokens: list[tuple[str, str]], atom):
        self.tokens, self.at, self.atom = tokens, 0, atom

    def peek(self) -> tuple[str, str] | None:
        return self.tokens[self.at] if self.at < len(self.tokens) else None

    def take(self) -> tuple[str, str]:
        token = self.peek()
        if token is None:
            raise _GiveUp
        self.at += 1
        return token

    def product(self):
        value = self.factor()
        while (token := self.peek()) is not None and token != ("op", ")"):
            if token in (("op", "*"), ("op", "/")):
                self.at += 1
                right = self.factor()
                value = _combine(value, right, 1 if token[1] == "*" else -1)
            else:  # juxtaposition: "N m"
                value = _combine(value, self.factor(), 1)
        return value

    def factor(self):
        kind, text = self.take()
        if (kind, text) == ("op", "("):
            value = self.product()
            if self.take() != ("op", ")"):
                raise _GiveUp
        elif kind == "name":
            value = self.atom(text)
        else:
            raise _GiveUp
        if self.peek() in (("op", "^"), ("op", "**")):
            self.at += 1
            kind, exponent = self.take()
            if kind != "int":
                raise _GiveUp
            value = _power(value, int(exponent))
        return value


def _combine(left, right, sign: int):
    """Product (sign 1) or quotient (-1) of two (units, dimension) pairs; units are
    (base unit, exponent) counts, so that the factor is multiplied out once."""
    units = dict(left[0])
    for name, exponent in right[0].items():
        units[name] = units.get(name, 0) + sign * exponent
    return units, tuple(a + sign * b for a, b in zip(left[1], right[1]))


def _power(value, exponent: int):
    return {name: e * exponent for name, e in value[0].items()}, tuple(d * exponent for d in value[1])


def _symbol(text: str):
    entry = SYMBOLS.get(text)
    if entry is None:
        raise _GiveUp
    prefix, base, dimension = entry
    return {(prefix, base): 1}, dimension


@lru_cache(maxsize=None)
def _unit(text: str) -> tuple[tuple[tuple[tuple[str, str], int], ...], tuple[int, int, int, int]] | None:
    """The unit part as ((prefix, base name), exponent) terms and its dimension, or None."""
    try:
        parser = _Product(_tokens(text), _symbol)
        units, dimension = parser.product()
        if parser.peek() is not None:
            raise _GiveUp
    except _GiveUp:
        return None
    return tuple(units.items()), dimension


def read(text: str):
    """``"1.5 in"`` -> (1.5, ((("", "inch"), 1),), length powers); a plain number ``"0.25"``
    -> (0.25, (), None); None for a string left to pint (see the module's docstring). The
    SI factor of the terms is :mod:`webline.units`' to multiply out (its exact table)."""
    match = _NUMBER.fullmatch(text)
    if match is None:
        return None
    written = match.group(1)
    # pint reads an integer as int ("-0" is 0, not -0.0), anything else as float
    number = float(int(written)) if _INTEGER.fullmatch(written) else float(written)
    if not math.isfinite(number):
        return None
    if match.group(2) is None:
        return number, (), None
    unit = _unit(match.group(2))
    if unit is None:
        return None
    return number, unit[0], unit[1]


def quantity(text: str) -> tuple[float, tuple[int, int, int, int] | None] | None:
    """SI value and dimension (powers of :data:`BASES`; None for a plain number) of a string
    of the common units; None when pint must read it. The unit part's factor is multiplied
    out exactly and rounded once, as webline.units does with pint's parse."""
    read_ = read(text)
    if read_ is None:
        return None
    number, terms, dimension = read_
    return number * _factor(terms), dimension


@lru_cache(maxsize=None)
def _factor(terms: tuple) -> float:
    factor = Fraction(1)
    for (prefix, base), exponent in terms:
        factor *= (PREFIX_SCALES[prefix] * EXACT_SI_FACTORS[base]) ** exponent
    return float(factor)


_DIMENSION_WORDS = {"length": _L, "mass": _M, "time": _T, "current": _I, "force": _FORCE}


@lru_cache(maxsize=None)
def dimension_of(expression: str) -> tuple[int, int, int, int]:
    """The powers of :data:`BASES` of a pint dimensionality expression as
    webline.units.DIMENSIONS writes them (``"[force] * [length] / [current]"``, ``"[]"``,
    ``"1 / [time]"``)."""
    text = expression.strip()
    if text == "[]":
        return _NONE
    text = re.sub(r"\[(\w+)\]", r"\1", re.sub(r"^1\s*/", "one /", text))

    def atom(name: str):
        if name == "one":
            return {}, _NONE
        if name not in _DIMENSION_WORDS:
            raise _GiveUp
        return {}, _DIMENSION_WORDS[name]

    try:
        parser = _Product(_tokens(text), atom)
        _, dimension = parser.product()
        if parser.peek() is not None:
            raise _GiveUp
    except _GiveUp:
        raise ValueError(f"not a dimensionality expression of webline.units: {expression!r}") from None
    return dimension
