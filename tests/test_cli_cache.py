"""The `webline` command keeps numba's compiled kernels in a per-user cache folder when
NUMBA_CACHE_DIR is unset, and uses the user's folder when it is set. Each command runs in
a subprocess with a temporary HOME, as a user's shell would start it."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from file_cases import write_case
from webline.cli import numba_cache_dir

#: The console script of this environment (installed next to the interpreter).
WEBLINE = Path(sys.executable).with_name("webline")


def user_env(home: Path, **extra: str) -> dict[str, str]:
    """The environment of a user whose home is ``home``: no numba or XDG cache set."""
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME")}
    env.update(HOME=str(home), MPLBACKEND="Agg", **extra)
    return env


#: What the console script does (import webline.cli as the `webline` program), then report the
#: cache folder numba's config and a kernel's cache locator use.
PROBE = """
import os, sys
sys.argv[0] = os.path.join(os.path.dirname(sys.executable), "webline")
import webline.cli
from numba.core import config
from webline.kernel import friction
print(os.environ.get("NUMBA_CACHE_DIR"))
print(config.CACHE_DIR)
print(friction.band_brake_drag._cache._impl.locator.get_cache_path())
"""


def probe(env: dict[str, str]) -> list[str]:
    done = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return done.stdout.splitlines()


def test_the_command_sets_a_per_user_cache_when_unset(tmp_path):
    """NUMBA_CACHE_DIR unset: the command sets it to ~/.cache/webline/numba, numba's config
    follows, and the kernels already decorated by the package import cache there."""
    env_var, config_dir, kernel_dir = probe(user_env(tmp_path))
    expected = tmp_path / ".cache" / "webline" / "numba"
    assert env_var == config_dir == str(expected)
    assert Path(kernel_dir).parent == expected
    assert expected.is_dir()


def test_the_command_respects_a_cache_the_user_set(tmp_path):
    """NUMBA_CACHE_DIR set: kept as it is, nothing created under ~/.cache/webline."""
    mine = tmp_path / "my-numba-cache"
    env_var, config_dir, kernel_dir = probe(user_env(tmp_path / "home", NUMBA_CACHE_DIR=str(mine)))
    assert env_var == config_dir == str(mine)
    assert Path(kernel_dir).parent == mine
    assert not (tmp_path / "home" / ".cache" / "webline").exists()


def test_xdg_cache_home_and_the_temporary_fallback(tmp_path, monkeypatch):
    """$XDG_CACHE_HOME is honoured (platformdirs' rule); a home where the folder cannot be made
    (here a file, not a folder) falls back on a folder in the temporary directory."""
    if sys.platform in ("win32", "darwin"):
        pytest.skip("the XDG layout is Linux's")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert numba_cache_dir() == tmp_path / "xdg" / "webline" / "numba"
    home = tmp_path / "not-a-folder"
    home.write_text("")
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.setenv("TMPDIR", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", None)  # re-read TMPDIR
    folder = numba_cache_dir()
    assert folder.is_dir() and folder.parent.parent == tmp_path / "tmp"
    assert folder.parent.name.startswith("webline-")


def index_files(folder: Path) -> dict[Path, int]:
    """numba's cache index files under ``folder`` and their modification times [ns]."""
    return {p: p.stat().st_mtime_ns for p in folder.rglob("*.nbi")}


@pytest.mark.slow  # compiles the engine from a cold cache in a subprocess: minutes
def test_compiled_kernels_are_reused_between_commands(tmp_path):
    """`webline run` twice with a fresh HOME: the first compiles into ~/.cache/webline/numba,
    the second loads from there (no index file rewritten). The same folder given as
    NUMBA_CACHE_DIR to another user is used as it is (nothing under that user's home)."""
    _, scenario = write_case(tmp_path)
    home = tmp_path / "home"
    home.mkdir()
    # --overwrite: each run replaces the previous one's output set (docs/outputs.md)
    command = [str(WEBLINE), "run", str(scenario), "-o", str(tmp_path / "out"), "--overwrite"]
    first = subprocess.run(command, env=user_env(home), capture_output=True, text=True, timeout=600)
    assert first.returncode == 0, first.stderr
    cache = home / ".cache" / "webline" / "numba"
    written = index_files(cache)
    assert written, "the first command left no compiled kernel in the per-user cache"
    second = subprocess.run(command, env=user_env(home), capture_output=True, text=True, timeout=600)
    assert second.returncode == 0, second.stderr
    assert index_files(cache) == written
    other = tmp_path / "other"
    other.mkdir()
    third = subprocess.run(command, env=user_env(other, NUMBA_CACHE_DIR=str(cache)), capture_output=True,
                           text=True, timeout=600)
    assert third.returncode == 0, third.stderr
    assert index_files(cache) == written
    assert not (other / ".cache" / "webline").exists()


#: The Python API with no command: import webline (after numba, for ``numba_first``), then compile
#: the smallest cached kernel (the speed profile's) and report where numba's config points.
API_PROBE = """
import sys
if sys.argv[1] == "numba_first":
    import numba  # a notebook that imported numba before webline
import numpy as np
import webline
from numba.core import config
from webline.kernel.profile import profile_speed_accel
profile_speed_accel(0.5, np.array([0.0, 1.0]), np.array([0.0, 2.0]), 0.0)
print(config.CACHE_DIR)
"""


@pytest.mark.parametrize("order", ["webline_first", "numba_first"])
def test_the_python_api_uses_the_per_user_cache(tmp_path, order):
    """``import webline`` with NUMBA_CACHE_DIR unset: kernels compiled from Python are cached in
    ~/.cache/webline/numba, the folder of the command and of make (not the package's
    __pycache__), also when numba was imported first."""
    done = subprocess.run([sys.executable, "-c", API_PROBE, order], env=user_env(tmp_path), capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    expected = tmp_path / ".cache" / "webline" / "numba"
    assert done.stdout.split() == [str(expected)]
    assert [p.name for p in index_files(expected)] and all("profile_shape" in p.name for p in index_files(expected))


@pytest.mark.slow  # compiles the engine from a cold cache in a subprocess: minutes
def test_a_simulate_call_compiles_into_the_per_user_cache(tmp_path):
    """``simulate`` from Python, fresh HOME, NUMBA_CACHE_DIR unset: the engine's kernels land
    in ~/.cache/webline/numba, where the next ``webline run`` loads them."""
    script = ("from conftest import idler_section, ideal_control\n"
              "from webline import Scenario, SpeedProfile, simulate\n"
              "simulate(idler_section(), Scenario(profile=SpeedProfile([(0.0, 1.0)]), "
              "control=ideal_control(), duration=0.01, dt=1e-4, initial_tension=50.0))\n")
    done = subprocess.run([sys.executable, "-c", script], env=user_env(tmp_path, PYTHONPATH=str(Path(__file__).parent)),
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr
    written = {p.name.split(".")[0] for p in index_files(tmp_path / ".cache" / "webline" / "numba")}
    assert {"integrate", "rhs"} <= written, written
