"""Every shell command in README.md and docs/*.md runs on the files that ship.

The commands are read from the fenced code blocks (plain, ``bash``, ``sh``, ``shell``,
``console``): a line that starts with ``webline``, ``.venv/bin/...``, ``make`` or
``python``, joined with its ``\\``-continued lines, its trailing ``# comment`` dropped.
Each is run as written (``webline`` and ``.venv/bin/webline`` are this checkout's
command) in one shared folder in which ``examples/`` is the repository's, so the
commands that write ``out/...`` or ``docs/...`` write there, not into the checkout.
Each must exit 0, or with the error the docs give for it (:data:`DOCUMENTED_ERRORS`);
a ``--json`` command must print JSON only. Commands that cannot run in a test are
listed in :data:`NOT_RUN` with the reason; a new command in the docs that is neither
run nor listed fails :func:`test_every_docs_command_is_run_or_listed`.

The commands that run the engine (``run``, ``experiment``, ``sweep``) are marked slow:
with a warm numba cache they take seconds to a minute or two each, with a cold one the
first compiles for minutes. They share one folder, so ``sweep-plot`` draws what ``sweep``
wrote and ``--resume`` finds the finished sweep.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BIN = Path(sys.executable).parent
_FENCE = re.compile(r"^\s*```(\w*)\s*$")
_COMMAND = re.compile(r"^(webline|\.venv/bin/\S+|make|python)\b")

#: Commands not run here, with the reason (the text exactly as extracted).
NOT_RUN = {
    "make demo": "sets up .venv and runs the demo: the test suite runs inside that set-up "
                 "(benchmarks/bench_cold_start.py --demo times it on a fresh clone)",
    "make test": "runs this test suite itself",
    ".venv/bin/python benchmarks/audit_vs_simulation.py": "a benchmark, minutes of simulation (docs/audit.md)",
    ".venv/bin/python -m pytest tests/test_audit_simulation.py -q": "a part of this test suite",
    'webline run examples/ewl/startup.toml -o out/ewl-startup [--csv] [--duration "2 s"] [--no-plots] [--overwrite]':
        "a synopsis: the options in brackets are optional (the plain command runs from README.md)",
    "webline experiment parasitic examples/ewl/startup.toml -o out/parasitic": "15 start-ups, Whitworth and SFDR "
        "at their accuracy-limited step: several minutes (docs/experiments.md); the --json form below runs",
    "webline experiment parasitic examples/ewl/startup.toml -o docs/figures/parasitic-rusty":
        "regenerates a committed figure: the same runs as out/parasitic, minutes",
    'webline experiment parasitic examples/ewl/startup.toml --cof 0.12 --weights "0, 1.419, 1.568 lbf" '
    '-o docs/figures/parasitic-cleaned': "regenerates a committed figure (the --json form of these runs is run)",
}
_CALIBRATE = ('webline calibrate examples/ewl/startup.toml --cof 0.24 --fit "idler 9.band_brake.cof=0.4:0.05:1.5" '
              '--fit "idler 9.roughness=1 um:0.3 um:6 um" --slip-between "1.745 lbf:2.245 lbf" '
              '--stop-between "2.245 lbf:2.569 lbf" --predict "idler 9.cof=0.12" --observed-slip "1.419 lbf" '
              '--observed-stop "1.568 lbf" --validate')
NOT_RUN[_CALIBRATE] = ("--validate bisects the fitted thresholds on full runs: many minutes; the fit itself "
                       "runs in tests/test_calibrate.py")

#: Commands the docs show failing, with the exit status and a fragment of the message they document.
DOCUMENTED_ERRORS: dict[str, tuple[int, str]] = {}

#: Subcommands that run the engine (minutes with a cold numba cache): marked slow, run
#: after the others in the docs' order (``sweep-plot`` reads the folder ``sweep`` wrote:
#: the slip map's 225 runs take about 30 s with a warm cache).
_ENGINE = {"run", "experiment", "calibrate", "sweep", "sweep-plot"}


def doc_commands() -> list[tuple[str, int, str]]:
    """(file, line, command) for every shell command in a fenced block of the docs."""
    found = []
    for path in DOCS:
        language, start, pending = None, 0, ""
        for number, line in enumerate(path.read_text().splitlines(), 1):
            fence = _FENCE.match(line)
            if fence and language is None:
                language, start, pending = fence.group(1), number, ""
                continue
            if line.strip().startswith("```") and language is not None:
                language = None
                continue
            if language not in ("", "bash", "sh", "shell", "console"):
                continue
            text = line.strip()
            if not pending and not _COMMAND.match(text):
                continue
            pending = f"{pending} {text}".strip() if pending else text
            if pending.endswith("\\"):
                pending = pending[:-1].rstrip()
                continue
            found.append((path.relative_to(ROOT).as_posix(), start, _without_comment(pending)))
            pending = ""
    return found


def _without_comment(text: str) -> str:
    """The command without its trailing ``# comment`` (a ``#`` outside quotes after a space)."""
    quote = None
    for k, char in enumerate(text):
        if quote:
            quote = None if char == quote else quote
        elif char in "\"'":
            quote = char
        elif char == "#" and (k == 0 or text[k - 1].isspace()):
            return text[:k].rstrip()
    return text.rstrip()


COMMANDS = doc_commands()
RUN = list(dict.fromkeys(command for _, _, command in COMMANDS if command not in NOT_RUN))  # the docs' order


def test_the_docs_have_commands_and_every_listed_one_exists():
    """The extraction finds the commands (a broken parser would make the test below vacuous),
    and every command listed as not run is still in the docs (the list stays true)."""
    commands = {command for _, _, command in COMMANDS}
    assert len(commands) >= 25
    assert "webline check examples/ewl/line.toml" in commands
    stale = [command for command in NOT_RUN if command not in commands]
    assert not stale, stale


def test_every_docs_command_is_run_or_listed():
    for _, _, command in COMMANDS:
        assert command in RUN or command in NOT_RUN


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """Where the commands run: examples/ is the repository's, out/ and docs/ are scratch."""
    here = tmp_path_factory.mktemp("docs-commands")
    (here / "examples").symlink_to(ROOT / "examples", target_is_directory=True)
    (here / "docs" / "figures").mkdir(parents=True)
    return here


def _argv(command: str) -> list[str]:
    argv = shlex.split(command)
    head = argv[0]
    if head == "webline" or head.startswith(".venv/bin/"):
        argv[0] = str(BIN / Path(head).name)
    elif head == "python":
        argv[0] = sys.executable
    return argv


def _params(engine: bool):
    marks = [pytest.mark.slow] if engine else []
    return [pytest.param(c, id=c[:90], marks=marks) for c in RUN if (shlex.split(c)[1] in _ENGINE) == engine]


def _run(command: str, folder: Path) -> None:
    env = {**os.environ, "MPLBACKEND": "Agg", "COLUMNS": "100"}
    done = subprocess.run(_argv(command), cwd=folder, env=env, capture_output=True, text=True, timeout=1800,
                          stdin=subprocess.DEVNULL)
    status, fragment = DOCUMENTED_ERRORS.get(command, (0, ""))
    assert done.returncode == status, f"{command}\nexit {done.returncode}\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}"
    if fragment:
        assert fragment in done.stdout + done.stderr
    if "--json" in shlex.split(command) and status == 0:
        json.loads(done.stdout)  # JSON only on stdout


@pytest.mark.parametrize("command", _params(engine=False))
def test_docs_command_without_the_engine(command, folder):
    _run(command, folder)


@pytest.mark.parametrize("command", _params(engine=True))
def test_docs_command_with_the_engine(command, folder):
    _run(command, folder)


def test_the_example_data_are_what_their_script_writes(tmp_path):
    """examples/data/*.csv are make_data.py's output byte for byte (seeded): the files the docs
    use come from the models the script states, not from an edit by hand."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_data", ROOT / "examples" / "data" / "make_data.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    written = module.main(tmp_path)
    assert {p.name for p in written} == {p.name for p in (ROOT / "examples" / "data").glob("*.csv")}
    for path in written:
        assert path.read_bytes() == (ROOT / "examples" / "data" / path.name).read_bytes(), path.name


def test_the_spin_down_files_hold_the_stated_model():
    """cold.csv's first run is the stated spin-down: straight-line (Coulomb-dominated) decay at
    M_c/J = 0.013 / 3.49e-3 = 3.72 rad/s^2 less the small viscous part, within the noise."""
    import numpy as np
    import pandas as pd

    frame = pd.read_csv(ROOT / "examples" / "data" / "cold.csv")
    run = frame[["time [s]", "run 1 [rad/s]"]].dropna()
    moving = run[run["run 1 [rad/s]"] > 2.0]
    slope = np.polyfit(moving["time [s]"], moving["run 1 [rad/s]"], 1)[0]
    # d omega/dt = -(M_c + B omega)/J: between -(0.013 + 1e-5 * 27)/J and -0.013/J
    inertia = 0.0034917599869369823
    assert -(0.013 + 1e-5 * 27) / inertia - 0.05 < slope < -0.013 / inertia + 0.05  # 0.05: noise on the fit
