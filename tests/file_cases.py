"""Small valid line and scenario files for the file-format and command-line tests.

Each test writes them to a temporary folder, usually after one edit that makes them
invalid in one specific way.
"""

from __future__ import annotations

from pathlib import Path

LINE = """\
name = "test line"

[web]
modulus = "4.8 GPa"
width = "6 in"
thickness = "2 mil"

[[element]]
kind = "driven"
name = "pull 1"
radius = "3 in"
inertia = "0.05 kg m^2"

[[element]]
kind = "span"
name = "span 1"
length = "1 m"

[[element]]
kind = "idler"
name = "idler 2"
radius = "1.5 in"
inertia = "0.0035 kg m^2"
wrap = "90 deg"
bearing = { coulomb = "0.01 N m" }

[[element]]
kind = "span"
name = "span 2"
length = "1 m"

[[element]]
kind = "driven"
name = "pull 3"
radius = "3 in"
inertia = "0.05 kg m^2"
"""

SCENARIO = """\
line = "line.toml"
name = "test run"
duration = "1 s"
exit_tension = "20 lbf"
initial_tension = "20 lbf"

[profile]
points = [["0 s", "100 fpm"]]

[control."pull 1"]
type = "ideal"

[control."pull 3"]
type = "ideal"
speed_ratio = 1.001
"""


def write_case(folder: Path, line: str = LINE, scenario: str | None = SCENARIO) -> tuple[Path, Path | None]:
    """Write ``line.toml`` (and ``run.toml``) into ``folder``; returns their paths."""
    line_path = folder / "line.toml"
    line_path.write_text(line)
    scenario_path = None
    if scenario is not None:
        scenario_path = folder / "run.toml"
        scenario_path.write_text(scenario)
    return line_path, scenario_path


def edit(text: str, old: str, new: str) -> str:
    """``text`` with the one occurrence of ``old`` replaced (fails loudly if it is not there)."""
    assert text.count(old) == 1, f"{old!r} occurs {text.count(old)} times"
    return text.replace(old, new)
