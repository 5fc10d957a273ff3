"""Small sweep files on the shipped EWL line, for the sweep tests.

Each test writes one to a temporary folder (the base scenario is the shipped
examples/ewl/startup.toml, by absolute path) and may edit it to be invalid in one way.
"""

from __future__ import annotations

from pathlib import Path

STARTUP = (Path(__file__).resolve().parents[1] / "examples" / "ewl" / "startup.toml").as_posix()

#: 2 COF x 2 speeds x 2 hanging weights, 2 s of a start-up: idler 9 slips at COF 0.1
#: with 3.4 lbf hung on it (drag about 24 N against a capacity of about 15 N).
SWEEP = f"""\
name = "small EWL sweep"
scenario = "{STARTUP}"
chunk_size = 3

[set]
"scenario.slip_model" = "stick_slip"
"scenario.duration" = "2 s"
"profile.ramp_time" = "4 s"
"idler 9.band_brake" = {{ weight = "0 lbf", wrap = "180 deg", cof = 0.3 }}

[[parameter]]
name = "idler 9.cof"
values = [0.10, 0.30]

[[parameter]]
name = "profile.top_speed"
range = {{ start = "200 fpm", stop = "400 fpm", num = 2 }}

[[parameter]]
name = "idler 9.band_brake.weight"
values = ["0 lbf", "3.4 lbf"]

[keep]
rollers = ["idler 9", "idler 8"]
spans = ["span 8", "span 9"]
"""


def write_sweep(folder: Path, text: str = SWEEP, name: str = "sweep.toml") -> Path:
    path = Path(folder) / name
    path.write_text(text)
    return path


def edit(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)
