"""The stable-step estimate kept on disk (webline.stability, webline.cache): ``webline
check`` reads it instead of loading numba, and what it prints is the estimate computed
afresh, bit for bit. An entry is served only for exactly the inputs it was computed from:
another line, scenario, kernel code or layout gives another key."""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from webline import stability
from webline.cache import read_entry, stability_cache_dir, write_entry
from webline.cli import app
from webline.compile import compile_line
from webline.files.load import read_any

ROOT = Path(__file__).resolve().parents[1]
STARTUP = ROOT / "examples" / "ewl" / "startup.toml"


@pytest.fixture
def cache_folder(tmp_path, monkeypatch):
    """A stability cache of the test's own: the folder sits beside NUMBA_CACHE_DIR, which
    numba read at its import already (so its kernels stay in the session's cache)."""
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba"))
    return stability_cache_dir()


def _compiled(path: Path = STARTUP):
    loaded = read_any(path)
    return compile_line(loaded.line.line, loaded.scenario)


def _check_json() -> dict:
    done = CliRunner().invoke(app, ["check", str(STARTUP), "--json"])
    assert done.exit_code == 0, done.output
    return json.loads(done.output)["stability"]


def _fresh(compiled) -> stability.StabilityEstimate:
    """The estimate computed now (cached=False always computes; it stores it too)."""
    return stability.estimate_stable_step(compiled, cached=False)


def test_check_prints_the_uncached_estimate_before_and_after_it_is_stored(cache_folder):
    assert not cache_folder.exists()
    first = _check_json()                                   # computed, then stored
    assert len(list(cache_folder.glob("*.json"))) == 1
    second = _check_json()                                  # read from the entry
    expected = _fresh(_compiled())
    for report in (first, second):
        assert report["max stable dt [s]"] == expected.max_dt
        assert report["default dt [s]"] == expected.default_dt
        assert report["fastest mode [rad/s]"] == expected.fastest_mode


def test_a_stored_entry_is_not_what_check_computes_but_what_it_reads(cache_folder):
    """The entry is really used (so the test above compared a read, not a recomputation):
    a doctored value under the right key is what check prints, and a changed input does not
    reach it."""
    compiled = _compiled()
    _fresh(compiled)
    (entry_file,) = cache_folder.glob("*.json")
    key = entry_file.stem
    doctored = {name: float(0.125).hex() for name in ("max_dt", "default_dt", "fastest_mode")}
    write_entry(cache_folder, key, doctored)
    assert _check_json()["max stable dt [s]"] == 0.125
    other = dataclasses.replace(compiled.scenario, duration=compiled.scenario.duration + 1.0)
    assert stability.estimate_stable_step(compile_line(compiled.line, other), cached=True).max_dt != 0.125


def test_every_input_of_the_estimate_is_in_its_key(cache_folder):
    """One changed roller inertia, span length, duration or operating speed: another key."""
    compiled = _compiled()
    states = [stability.operating_state(compiled, 0.0)]
    base = stability.estimate_key(compiled, states)
    line = compiled.line
    idler = next(r for r in line.rollers if r.kind == "idler")
    span = line.spans[3]
    heavier = dataclasses.replace(line, elements=[dataclasses.replace(e, inertia=e.inertia * 1.001) if e is idler
                                                  else e for e in line.elements])
    longer = dataclasses.replace(line, elements=[dataclasses.replace(e, length=e.length * 1.001) if e is span else e
                                                 for e in line.elements])
    scenario = compiled.scenario
    later = dataclasses.replace(scenario, duration=scenario.duration * 2)
    keys = {base}
    for other_line, other_scenario in ((heavier, scenario), (longer, scenario), (line, later)):
        other = compile_line(other_line, other_scenario)
        keys.add(stability.estimate_key(other, [stability.operating_state(other, 0.0)]))
    keys.add(stability.estimate_key(compiled, [stability.operating_state(compiled, 1.0)]))
    assert len(keys) == 5


def test_the_key_covers_the_code_the_kernel_loads():
    """Every webline module that importing the right-hand side loads is hashed into the key
    (so an edited equation cannot be served a stale estimate), except the package's start-up
    (__init__, cache.py: where the caches live, no number of the estimate)."""
    probe = ("import sys, webline.kernel.rhs\n"
             "print('\\n'.join(m.__file__ for n, m in sys.modules.items() if n.startswith('webline') "
             "and getattr(m, '__file__', None)))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    package = Path(stability.__file__).resolve().parent
    loaded = {Path(line).resolve().relative_to(package).as_posix() for line in done.stdout.split()}
    hashed = {part for part in stability._CODE}
    uncovered = {module for module in loaded - {"__init__.py", "cache.py"}
                 if module not in hashed and module.split("/")[0] not in hashed}
    assert not uncovered, f"loaded by the kernel, not in the key: {sorted(uncovered)}"
    assert "stability.py" in hashed


def test_an_unreadable_or_foreign_entry_is_computed_again(cache_folder):
    compiled = _compiled()
    expected = _fresh(compiled)
    (entry_file,) = cache_folder.glob("*.json")
    key = entry_file.stem
    entry_file.write_text("{ half an entry")
    assert read_entry(cache_folder, key) is None
    assert stability.estimate_stable_step(compiled, cached=True) == expected
    entry = json.loads(entry_file.read_text())      # rewritten whole
    assert entry["key"] == key
    entry["key"] = "0" * 64                          # an entry copied from another key
    entry["max_dt"] = float(0.125).hex()
    entry_file.write_text(json.dumps(entry))
    assert stability.estimate_stable_step(compiled, cached=True) == expected


def test_check_reading_the_entry_loads_no_numba(tmp_path):
    """What the cache is for: a second ``webline check`` answers without importing numba (a
    subprocess; this test process has numba loaded). Its numba cache is empty, so the entry
    must come from the stability cache written by the first (in this process)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    os.environ["NUMBA_CACHE_DIR"], saved = env["NUMBA_CACHE_DIR"], os.environ.get("NUMBA_CACHE_DIR")
    try:
        _fresh(_compiled())                          # stored in tmp_path/stability
    finally:
        if saved is None:
            del os.environ["NUMBA_CACHE_DIR"]
        else:
            os.environ["NUMBA_CACHE_DIR"] = saved
    probe = ("import atexit, sys\n"
             "atexit.register(lambda: print('numba loaded:', 'numba' in sys.modules, file=sys.stderr))\n"
             f"sys.argv = ['webline', 'check', {str(STARTUP)!r}]\n"
             "from webline.cli import app\napp()")
    done = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "numba loaded: False" in done.stderr
    assert "largest stable RK4 step" in done.stdout
