"""The common units read without pint (webline.common_units) give what pint's path of
webline.units.to_si gives, bit for bit: the reference here is pint's own parse of each
string (its canonical unit names, prefixes and dimensionality), an independent reader of
the same text. Equality is exact, not within a tolerance: both paths multiply the same
exact rational factors out and round once, so any difference is a bug in the reader."""

from __future__ import annotations

import math
import random
import subprocess
import sys
import tomllib
from fractions import Fraction
from pathlib import Path

import pytest

from webline import common_units, units

ROOT = Path(__file__).resolve().parents[1]


def _pint_dimension(dimensionality) -> tuple[int, ...]:
    """pint's dimensionality as powers of common_units.BASES (no other base may occur)."""
    powers = dict(dimensionality)
    found = tuple(int(powers.pop(f"[{base}]", 0)) for base in common_units.BASES)
    assert not powers, f"a base dimension outside {common_units.BASES}: {powers}"
    return found


def _identical(read, expected) -> bool:
    """Equal values with equal signs (-0.0 is not 0.0 bit for bit) and equal dimensions."""
    return (read[0] == expected[0] and math.copysign(1.0, read[0]) == math.copysign(1.0, expected[0])
            and read[1] == expected[1])


def _by_pint(text: str) -> tuple[float, tuple[int, ...]]:
    si, dimensionality = units.parse_quantity(text)
    return si, _pint_dimension(dimensionality)


@pytest.mark.parametrize("symbol", sorted(common_units.SYMBOLS))
def test_each_symbol_is_the_unit_pint_reads(symbol):
    """pint reads the symbol as one unit, of the canonical name, prefix, exact factor and
    dimension the table gives it."""
    prefix, base, dimension = common_units.SYMBOLS[symbol]
    registry = units.registry()
    quantity = registry.Quantity(units._MIL_TOKEN.sub("thou", f"1 {symbol}"))
    (name, exponent), = quantity._units.items()
    assert exponent == 1 and name == prefix + base
    assert (prefix, base, "") in registry.parse_unit_name(name)
    assert units._exact_factor(name) == common_units.PREFIX_SCALES[prefix] * units.EXACT_SI_FACTORS[base]
    if prefix:
        assert common_units.PREFIX_SCALES[prefix] == Fraction(str(registry._prefixes[prefix].converter.scale))
    assert _pint_dimension(quantity.dimensionality) == dimension


@pytest.mark.parametrize("dimension", sorted(units.DIMENSIONS))
def test_each_field_dimension_is_pints(dimension):
    expression = units.DIMENSIONS[dimension].dimensionality
    assert common_units.dimension_of(expression) == _pint_dimension(units._dimensionality(expression))


def _strings(document):
    if isinstance(document, dict):
        for value in document.values():
            yield from _strings(value)
    elif isinstance(document, list):
        for value in document:
            yield from _strings(value)
    elif isinstance(document, str):
        yield document


def shipped_quantities() -> list[str]:
    """Every quantity string (a number and a unit) of the shipped example files."""
    found = set()
    for path in sorted((ROOT / "examples").rglob("*.toml")):
        for text in _strings(tomllib.loads(path.read_text(encoding="utf-8"))):
            unit = units.unit_text(text)
            if unit:
                found.add(text)
    return sorted(found)


def test_every_quantity_of_the_shipped_examples_is_read_without_pint_as_pint_reads_it():
    quantities = shipped_quantities()
    assert len(quantities) > 50  # the examples were found
    for text in quantities:
        read = common_units.quantity(text)
        assert read is not None, f"{text!r} is left to pint"
        assert _identical(read, _by_pint(text)), text


def test_to_si_is_bit_identical_with_and_without_pint(monkeypatch):
    """Through to_si, for every dimension a shipped quantity converts to (a tension per
    width too): the fast path's float equals the pint path's."""
    fast = {}
    for text in [*shipped_quantities(), "2 pli", "3.3 PLI", "350 N/m", "0.5 lbf/in", "700 kpsi", "200 rpm"]:
        for dimension in units.DIMENSIONS:
            try:
                fast[text, dimension] = units.to_si(text, dimension, width=1.3)
            except units.UnitError:
                pass
    monkeypatch.setattr(units, "_read_common", lambda *args: None)
    for (text, dimension), value in fast.items():
        again = units.to_si(text, dimension, width=1.3)
        assert _identical((again, None), (value, None)), (text, dimension)
    assert {dimension for _, dimension in fast} >= {"length", "angle", "inertia", "torque", "speed", "modulus",
                                                     "angular speed"}
    assert fast["2 pli", "tension"] == units.to_si("2 pli", "force per width") * 1.3


_NUMBERS = ("2", "-1.5", "1e3", ".5", "2.", "+3", "1.25E-2", "0.0035", "4.8", "-0", "7e-07")


def _random_units(rng: random.Random, depth: int = 0) -> str:
    parts = [rng.choice(sorted(common_units.SYMBOLS))]
    for _ in range(rng.randint(0, 2)):
        if depth < 1 and rng.random() < 0.2:
            factor = f"({_random_units(rng, depth + 1)})"
        else:
            factor = rng.choice(sorted(common_units.SYMBOLS))
        if rng.random() < 0.3:
            factor += rng.choice(("^", "**")) + rng.choice(("2", "3", "1"))
        parts.append(rng.choice((" ", " ", "*", "/", " / ", " * ")) + factor)
    return "".join(parts)


def test_generated_unit_strings_read_as_pint_reads_them():
    """Products, quotients (left to right), powers and parentheses of the symbols: value
    and dimension equal pint's for each string the reader accepts, and it accepts them
    all (they use only what it reads)."""
    rng = random.Random(20261217)
    for _ in range(1500):
        text = f"{rng.choice(_NUMBERS)} {_random_units(rng)}"
        read = common_units.quantity(text)
        assert read is not None, text
        si, dimension = _by_pint(text)
        assert _identical(read, (si, dimension)), text


@pytest.mark.parametrize("text", ["1,000 N", "2 N per m", "3 m squared", "1.5in", "in", "2 foot", "1 N m^0.5",
                                  "5 m^-1", "1 / s", "inf N", "1_000 N", "3 (m", "3 m)", "2 ** m", "4 lbf lb^",
                                  "1e400 N", "2 N 3"])
def test_what_the_reader_does_not_know_is_left_to_pint(text):
    """Commas, words pint rewrites, a missing space or number, unknown units, signed or
    fractional powers, numbers among the units: None, so to_si asks pint (which reads it
    or words the error as before)."""
    assert common_units.quantity(text) is None


def test_errors_are_still_worded_by_pint_path():
    with pytest.raises(units.UnitError, match="weight here is a force"):
        units.to_si("2.245 lb", "force", "element[3] 'dancer'.weight")
    with pytest.raises(units.UnitError, match="is a length, but this field is a speed"):
        units.to_si("3 in", "speed", "profile.top_speed")
    with pytest.raises(units.UnitError, match="web width is needed"):
        units.to_si("2 pli", "tension", "scenario.exit_tension")


def test_check_of_a_shipped_example_imports_no_pint(tmp_path):
    """What the fast path is for: ``webline check`` on the EWL start-up reads every unit
    without pint (a subprocess: this test process has imported pint)."""
    probe = ("import sys\nfrom webline.files.load import read_any\n"
             f"read_any({str(ROOT / 'examples' / 'ewl' / 'startup.toml')!r})\n"
             "from webline.cli.display import units_of_input\n"
             "print('pint' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "False"
