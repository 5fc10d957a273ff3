"""What a first command costs: ``webline --help`` and the file checks must not load the
engine's heavy dependencies (numba, scipy's integrators, pandas, matplotlib), which take
most of a second each to import; a command imports what it needs when it runs."""

from __future__ import annotations

import os
import subprocess
import sys

#: Imported by the console script before it parses its arguments: none of these may be.
HEAVY = ("numba", "scipy.integrate", "pandas", "matplotlib")

PROBE = """
import sys
import webline.cli
from webline import Line, Scenario, SpeedProfile  # the public names are still importable, lazily
SpeedProfile([(0.0, 0.0), (1.0, 1.0)])(0.5)      # evaluating a profile needs no compiler either
print(" ".join(name for name in {heavy!r} if name in sys.modules))
"""


def test_importing_the_command_loads_no_engine_dependency():
    env = {k: v for k, v in os.environ.items() if k != "PYTHONSTARTUP"}
    done = subprocess.run([sys.executable, "-c", PROBE.format(heavy=HEAVY)], env=env, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == [], f"imported at start-up: {done.stdout.strip()}"


def test_the_public_names_resolve_to_their_objects():
    """PEP 562 laziness keeps ``webline.X`` and ``from webline import *`` as they were; in
    particular ``webline.simulate`` stays the function after its submodule is imported."""
    import webline
    import webline.simulate as _  # noqa: F401  binds the submodule on the package (import system)
    from webline.simulate import simulate as the_function

    assert webline.simulate is the_function
    namespace: dict = {}
    exec("from webline import *", namespace)
    assert set(webline.__all__) <= set(namespace)
    assert all(getattr(webline, name) is namespace[name] for name in webline.__all__)


def test_the_profile_without_numba_is_the_engines_bit_for_bit():
    """SpeedProfile evaluates the profile formula in plain Python (no compiler at start-up);
    the engine runs numba's compile of the same function. Same IEEE operations in the same
    order (no fastmath), so the values must be identical, also in the rounded corners."""
    import numpy as np

    from webline import SpeedProfile
    from webline.kernel.profile import profile_speed_accel

    profile = SpeedProfile([(1, 0), (21, 2.032), (101, 2.032), (119, 0)], rounding=2.0)
    times = np.linspace(0.0, 120.0, 4801)  # every 25 ms: 80 samples in each 2 s corner
    speed, accel = profile.speed_and_acceleration(times)
    compiled = np.array([profile_speed_accel(t, profile.knot_times, profile.knot_speeds, 2.0) for t in times])
    assert np.array_equal(speed, compiled[:, 0]) and np.array_equal(accel, compiled[:, 1])
