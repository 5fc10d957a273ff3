"""The right-hand side compiled without the code of elements a line lacks
(``webline.kernel.parts.needed_parts``; issue 14's cold start).

numba prunes a branch on whether an argument is None before it types a function, so
``line_rhs(..., None)`` is the general right-hand side without the slip models, the nip's
force profile, the linear dancer, the tension controls and the filtered load cells. Two
facts make that safe, and each is checked here:

- a line that has any of those elements is given all the code (``needed_parts`` is
  ``ALL_PARTS``), one line per element;
- for a line that has none, the pruned right-hand side is the full one bit for bit
  (rates, per-roller and per-span outputs), at rest and at the operating speed: a pruned
  branch is one that would not have run.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from conftest import WEB, ideal_roller
from webline import IdealSpeed, Line, Scenario, Span, SpeedProfile
from webline.compile import compile_line
from webline.elements import LinearDancer
from webline.files import load_scenario
from webline.kernel.parts import ALL_PARTS, needed_parts
from webline.kernel.rhs import line_rhs
from webline.stability import operating_state, rhs_arguments

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def compiled_example(name: str, **changes):
    line, scenario = load_scenario(EXAMPLES / name)
    return compile_line(line, dataclasses.replace(scenario, **changes))


def linear_dancer_line():
    dancer = LinearDancer(name="dancer", radius=0.0381, inertia=3.5e-3, wrap=math.pi, carriage_mass=5.0,
                          damping=850.0, force=200.0, travel_min=-0.05, travel_max=0.05)
    line = Line(web=WEB, elements=[ideal_roller("A"), Span(name="a", length=1.0), dancer,
                                   Span(name="b", length=1.0), ideal_roller("C")])
    scenario = Scenario(profile=SpeedProfile([(0.0, 0.0)]), duration=1.0, initial_tension=100.0,
                        exit_tension=100.0, control={"A": IdealSpeed(), "C": IdealSpeed()}, slip_model="none")
    return compile_line(line, scenario)


@pytest.mark.parametrize("case", [
    "stick_slip rollers", "load-cell loop and taper winder, adhesion", "linear dancer",
])
def test_a_line_with_an_optional_element_gets_all_the_code(case):
    compiled = {
        "stick_slip rollers": lambda: compiled_example("ewl/startup.toml", slip_model="stick_slip"),
        "load-cell loop and taper winder, adhesion": lambda: compiled_example("full-line/startup.toml",
                                                                             slip_model="none"),
        "linear dancer": linear_dancer_line,
    }[case]()
    assert needed_parts(compiled.ri, compiled.gp) == ALL_PARTS
    assert not any(a is None for a in rhs_arguments(compiled, compiled.y0))  # left out: the default, all the code


def test_a_plain_line_is_pruned_and_the_pruned_rhs_is_the_full_one_bit_for_bit():
    compiled = compiled_example("ewl/startup.toml", slip_model="none")
    assert needed_parts(compiled.ri, compiled.gp) is None  # the EWL start-up has none of them
    for speed in (0.0, 2.03):  # at rest, and at 400 FPM
        y = operating_state(compiled, speed)
        pruned = rhs_arguments(compiled, y, t=5.0)
        full = rhs_arguments(compiled, y, t=5.0)[:-1]  # parts left out: all the code, as the general kernels
        assert pruned[-1] is None
        line_rhs(*pruned)
        line_rhs(*full)
        # dy, ro and so of each
        for a, b in zip((pruned[2], pruned[-3], pruned[-2]), (full[2], full[-2], full[-1])):
            np.testing.assert_array_equal(a, b)
