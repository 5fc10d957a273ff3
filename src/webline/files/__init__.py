"""Line and scenario files: TOML in shop-floor units, read into webline's Python objects.

>>> from webline.files import load_line, load_scenario      # doctest: +SKIP
>>> line, scenario = load_scenario("examples/ewl/startup.toml")  # doctest: +SKIP

The formats are described field by field in docs/file-formats.md.
"""

from .errors import FileFormatError
from .load import (
    LoadedLine, LoadedScenario, line_from_data, load_line, load_scenario, read_any, read_line,
    read_scenario, scenario_from_data,
)

__all__ = [
    "FileFormatError", "LoadedLine", "LoadedScenario", "line_from_data", "load_line", "load_scenario",
    "read_any", "read_line", "read_scenario", "scenario_from_data",
]
