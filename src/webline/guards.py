"""Guards against inputs that would run silently wrong or eat the machine.

Two kinds (docs/outputs.md, docs/sweeps.md):

- **Plausibility bounds** on physical inputs (lengths, radii, moduli, tensions,
  speeds): a value outside the range any web line has is almost always a unit or
  exponent slip (``1e300 m``, a modulus in Pa written as GPa), so it is refused with
  the field and the plausible range, before it surfaces as a misleading symptom (a
  modulus of 1e300 Pa otherwise shows up as "the line is too stiff for a fixed
  step"). The bounds are one table, :data:`PLAUSIBLE`, keyed by field name, so a field
  added to an element later is covered by adding one row. Element names must be
  printable text (no newline, NUL or other control character: they end up in
  tables, plot legends and column names).
- **Size guards**, computed from the inputs before anything is allocated: the
  samples a run saves (rows x values per row, :func:`check_run_size`), the
  scenarios of a sweep (:func:`check_count`) and the operating points of an audit.
  Above a limit the error names the field, the size, the memory it would take and
  how to make it smaller, and the flag (``--max-memory``, ``--max-scenarios``,
  ``--max-points``) or Python keyword that allows more.
"""

from __future__ import annotations

import math
import re
from dataclasses import fields, is_dataclass
from typing import Any

from .errors import LineDefinitionError

# -- size limits -------------------------------------------------------------------------

#: Largest memory a run's saved samples may take [bytes] unless allowed more. The saved
#: arrays are copied once into the result table, so the run needs about twice this.
MAX_RUN_MEMORY = 2_000_000_000
#: Most scenarios a sweep file may define unless allowed more (the parameter table is
#: held in memory, about 100 bytes per scenario and parameter, and fingerprinted).
MAX_SWEEP_SCENARIOS = 1_000_000
#: Most operating points one audit may evaluate unless allowed more.
MAX_AUDIT_POINTS = 100_000
#: Memory per roller and operating point of an audit [bytes], measured with tracemalloc on
#: the EWL line (10 rollers, 2,001 speeds): 0.73 kB for the audit objects, 3.44 kB at the
#: peak of building its table (``to_pandas``, what --csv and --json do); rounded up.
AUDIT_BYTES_PER_ROLLER_POINT = 3500
#: Memory per scenario and parameter column of a sweep's table [bytes]: a Python float
#: in a list (24 + 8 bytes), its repr in the fingerprint and its Parquet copy; rounded up.
SWEEP_BYTES_PER_VALUE = 100

_SIZE = re.compile(r"^\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*([kKMGT]?i?B?)\s*$")
_SIZE_FACTORS = {"": 1, "B": 1, "K": 1e3, "KB": 1e3, "KIB": 1024, "M": 1e6, "MB": 1e6, "MIB": 1024**2,
                 "G": 1e9, "GB": 1e9, "GIB": 1024**3, "T": 1e12, "TB": 1e12, "TIB": 1024**4}


class SizeLimitError(LineDefinitionError):
    """An input asks for more samples, scenarios or points than the limit allows."""


def human_bytes(count: float) -> str:
    """``3.2 GB``: a byte count for a message (decimal units, as disks are sold)."""
    for unit, factor in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if count >= factor:
            return f"{count / factor:.3g} {unit}"
    return f"{count:.0f} bytes"


def parse_size(text: str, where: str) -> int:
    """``"8 GB"``, ``"500MB"``, ``"2 GiB"`` or a bare number of bytes -> bytes."""
    match = _SIZE.match(text)
    factor = _SIZE_FACTORS.get(match.group(2).upper()) if match else None
    if match is None or factor is None:
        raise LineDefinitionError(where, "size", "must be a memory size such as '8 GB', '500 MB' or '2 GiB'", text)
    return int(float(match.group(1)) * factor)


def run_memory(n_rows: int, n_states: int, n_rollers: int, n_spans: int, roller_outputs: int,
               span_outputs: int) -> int:
    """Bytes of a run's saved samples: per row the time, the states and every output, float64,
    and each roller's two friction-mode columns (stuck, Coulomb sign: 8 bytes each) that a
    generated loop saves for :func:`webline.kernel.outputs.fill_outputs`."""
    return 8 * n_rows * (1 + n_states + n_rollers * (roller_outputs + 2) + n_spans * span_outputs)


def check_run_size(scenario, n_steps: int, save_every: int, dt: float, per_row: int, *,
                   max_memory: float | None = None) -> None:
    """Refuse a run whose saved samples would take more than ``max_memory`` bytes.

    Parameters
    ----------
    scenario : Scenario
    n_steps, save_every : int
        The step plan (:func:`webline.simulate.step_plan`).
    dt : float
        Step [s].
    per_row : int
        Bytes of one saved sample (:func:`run_memory` of one row).
    max_memory : float, optional
        Default :data:`MAX_RUN_MEMORY`.
    """
    limit = MAX_RUN_MEMORY if max_memory is None else max_memory
    n_rows = n_steps // save_every + 2
    need = n_rows * per_row
    if need <= limit:
        return
    interval = save_every * dt
    # the interval that keeps the run within the limit (and the usual 2,000 samples)
    fitting = scenario.duration / max(1, limit // per_row - 2)
    raise SizeLimitError(
        "scenario", "output_interval",
        f"the run would save {n_rows:,} samples (one every {interval:.3g} s over {scenario.duration:g} s) of "
        f"{per_row // 8:,} values each, about {human_bytes(need)} of memory, above the limit of "
        f"{human_bytes(limit)}: raise output_interval to {fitting:.3g} s or more (the default gives 2,000 "
        f"samples), or shorten the duration; to allow it, give --max-memory {human_bytes(2 * need).replace(' ', '')} "
        "(Python: simulate(..., max_memory=...))")


def check_count(element: str, field_name: str, count: float, limit: int, *, what: str, reduce: str, flag: str,
                bytes_each: float) -> None:
    """Refuse ``count`` items above ``limit``, naming the field, the size, the memory and the way out."""
    if count <= limit:
        return
    raise SizeLimitError(
        element, field_name,
        f"gives {count:,.0f} {what}, about {human_bytes(count * bytes_each)} of memory, above the limit of "
        f"{limit:,}: {reduce}; to allow it, give {flag}")


def check_audit_size(line, count: float, max_points: int | None = None) -> None:
    """Refuse an audit speed range of more than ``max_points`` speeds (default :data:`MAX_AUDIT_POINTS`)."""
    limit = MAX_AUDIT_POINTS if max_points is None else max_points
    check_count("audit", "speed range", count, limit, what="speeds",
                reduce="use a larger STEP or a narrower START:STOP",
                flag=f"--max-points {int(min(count, 1e18)):d} (Python: audit_speed_range(..., max_points=...))",
                bytes_each=AUDIT_BYTES_PER_ROLLER_POINT * len(line.rollers))


# -- plausibility bounds -----------------------------------------------------------------

#: Plausible range of each physical field, by field name: (low, high, SI unit, what).
#: Wide on purpose (an order of magnitude beyond any line the authors know of): they catch
#: unit and exponent slips, not unusual machines. Lower bounds only where a tiny value
#: cannot be a web line; ``None`` for no bound (the element's own check applies).
PLAUSIBLE: dict[str, tuple[float | None, float | None, str, str]] = {
    # geometry: spans from a millimetre (nip to roller) to a kilometre (festoon, dryer)
    "length": (1e-4, 1e3, "m", "span length"),
    # rollers from 1 mm radius (a wire guide) to 5 m (the largest wound paper rolls are 2.5 m)
    "radius": (1e-4, 5.0, "m", "roller radius"),
    "core_radius": (1e-4, 5.0, "m", "core radius"),
    "arm_length": (None, 10.0, "m", "dancer arm length"),
    "roughness": (None, 1e-3, "m", "surface roughness Rq"),
    # web: foils of 0.1 um to plate of 50 mm; widths to 20 m (paper machines are 10 m wide)
    "width": (1e-4, 20.0, "m", "web width"),
    "thickness": (1e-8, 0.05, "m", "web thickness"),
    # from soft nonwovens (10 kPa) to beyond diamond (1,000 GPa)
    "modulus": (1e4, 1.2e12, "Pa", "web modulus"),
    "density": (1.0, 25_000.0, "kg/m^3", "web density"),
    "EA": (None, 1e12, "N", "span stiffness EA"),
    # a 2.5 m radius, 10 m wide paper roll has J of about 6e5 kg m^2
    "inertia": (None, 1e7, "kg m^2", "inertia"),
    "core_inertia": (None, 1e7, "kg m^2", "core inertia"),
    "arm_inertia": (None, 1e7, "kg m^2", "arm inertia"),
    # tensions: steel strip lines reach about 1 MN
    "tension": (None, 1e7, "N", "tension"),
    "exit_tension": (None, 1e7, "N", "tension"),
    "initial_tension": (None, 1e7, "N", "tension"),
    "wound_in_tension": (None, 1e7, "N", "tension"),
    "weight": (None, 1e6, "N", "hanging weight"),
}
#: Fastest plausible line speed [m/s]: paper machines run at about 35 m/s.
MAX_LINE_SPEED = 200.0


def _bound_error(owner: str, name: str, value: float, low, high, unit: str, what: str) -> LineDefinitionError:
    if low is None:
        span = f"at most {high:g} {unit} in magnitude"
    else:
        span = f"between {low:g} and {high:g} {unit}"
    return LineDefinitionError(owner, name, f"is not a plausible {what}: expected {span} (check the unit and "
                                             "the exponent)", value)


def check_plausible(owner: str, obj: Any, prefix: str = "") -> None:
    """Check every field of dataclass ``obj`` (and of the dataclasses it holds) against :data:`PLAUSIBLE`."""
    for item in fields(obj):
        value = getattr(obj, item.name)
        name = f"{prefix}{item.name}"
        if is_dataclass(value) and not isinstance(value, type):
            check_plausible(owner, value, f"{name}.")
            continue
        bound = PLAUSIBLE.get(item.name)
        if bound is None or isinstance(value, bool) or not isinstance(value, (int, float)):
            continue
        low, high, unit, what = bound
        if not math.isfinite(value):
            continue  # the element's own checks say what a non-finite value means there
        if abs(value) > high or (low is not None and 0 < abs(value) < low):
            raise _bound_error(owner, name, value, low, high, unit, what)


def check_name(kind: str, name: str) -> None:
    """An element or line name must be printable text: no newline, NUL or other control character."""
    if isinstance(name, str) and not name.isprintable():
        bad = next(c for c in name if not c.isprintable())
        raise LineDefinitionError(kind, "name", f"must be printable text; it holds the control character "
                                                f"{bad!r} (a newline, tab or NUL)", name)


def check_line(line) -> None:
    """Names and plausibility bounds of a :class:`~webline.Line` (called by ``Line`` itself)."""
    check_name("line", line.name)
    check_plausible("web", line.web)
    for element in line.elements:
        check_name(element.name, element.name)
        check_plausible(element.name, element)


def check_scenario(scenario) -> None:
    """Plausibility bounds of a :class:`~webline.Scenario` (called by ``Scenario`` itself)."""
    check_name("scenario", scenario.name)
    for name in ("exit_tension", "initial_tension"):
        value = getattr(scenario, name, None)
        low, high, unit, what = PLAUSIBLE[name]
        if isinstance(value, (int, float)) and math.isfinite(value) and abs(value) > high:
            raise _bound_error("scenario", name, value, low, high, unit, what)
    for roller, controller in dict(scenario.control).items():
        if is_dataclass(controller):
            try:
                check_plausible(roller, controller)
            except LineDefinitionError as error:
                raise LineDefinitionError(error.element, f"control.{error.field}", error.expected, error.value) from None
    speeds = [v for _, v in scenario.profile.points]
    fastest = max((abs(v) for v in speeds if math.isfinite(v)), default=0.0)
    if fastest > MAX_LINE_SPEED:
        raise LineDefinitionError("scenario", "profile", f"reaches {fastest:.4g} m/s, not a plausible line speed: "
                                                         f"expected at most {MAX_LINE_SPEED:g} m/s (check the unit "
                                                         "and the exponent)", fastest)
    interval = scenario.output_interval
    if interval is not None and math.isfinite(interval) and interval > scenario.duration:
        raise LineDefinitionError("scenario", "output_interval",
                                  f"is longer than the duration ({scenario.duration:g} s): the run would save "
                                  "only its initial state; give output_interval <= duration", interval)


# -- line files that name themselves -----------------------------------------------------

def check_line_file(file: str, reference: str, line_path, data: Any) -> None:
    """A scenario's ``line = "..."`` must name a line file, not itself or another scenario file."""
    from pathlib import Path

    from .files.errors import FileFormatError

    if not isinstance(data, dict) or "web" in data or "line" not in data:
        return
    if Path(line_path).resolve() == Path(file).resolve():
        raise FileFormatError(file, [("line", f"names this very file ({reference!r}): a scenario's line must be a "
                                              "line file ([web] and [[element]] tables) or an inline [line] table")])
    onward = data["line"]
    circle = isinstance(onward, str) and (Path(line_path).parent / onward).resolve() == Path(file).resolve()
    what = (f"which names this file back (line = {onward!r}): a circle of scenario files" if circle
            else f"which is a scenario file (its own line = {onward!r})")
    raise FileFormatError(file, [("line", f"names {reference!r}, {what}, not a line file: point line at the "
                                          "line file itself ([web] and [[element]] tables); scenario files "
                                          "do not chain")])


__all__ = ["MAX_AUDIT_POINTS", "MAX_LINE_SPEED", "MAX_RUN_MEMORY", "MAX_SWEEP_SCENARIOS", "PLAUSIBLE",
           "SizeLimitError", "check_audit_size", "check_count", "check_line", "check_line_file", "check_name", "check_plausible",
           "check_run_size", "check_scenario", "human_bytes", "parse_size", "run_memory"]
