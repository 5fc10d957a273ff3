"""Write the example measurement files of docs/experiments.md from stated physical models.

    python examples/data/make_data.py          # rewrites the CSV files beside this script

The files stand in for the paper's measurements, which it shows only as figures: they
are synthetic, made from the closed forms below with the EWL's values and seeded noise,
so that every command of the docs runs on a file that ships. Each parameter names its
source: "paper" (the specification paper, /work/shared/reference/slip-paper.md), "line"
(examples/ewl/line.toml, which states its own sources), or "assumed" with the reason.

Spin-down (paper "Bearing Friction Experiment", Figure 12; physics-notes 5): the EWL
idler released from the line speed coasts under its bearing friction,
``J domega/dt = -M_c - B omega``, so ``omega(t) = (omega0 + M_c/B) e^{-Bt/J} - M_c/B``
until it stops. Capstan test (paper "Determining Coefficient of Friction", Lynch's
method): a strip over the stationary roller, ``T2 = T1 e^{mu theta}`` (the relation
behind the paper's slip criterion {11}).

Only numpy is used (no webline code): the files are an independent formulation that
the fits in webline.experiments must recover.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
SEED = 20240601  # fixed: the files are reproducible byte for byte

# -- the EWL idler (line: examples/ewl/line.toml [defaults.idler]) ---------------------------
RADIUS = 1.5 * 0.0254                 # m; paper: 3 inch diameter idlers
INERTIA = 0.0034917599869369823       # kg m^2; line: steel shell 3 in OD, 1/8 in wall, 18 in face
WARM_COULOMB = 0.01                   # N m; line: the idler bearing's Coulomb torque (run in)
COLD_COULOMB = 0.013                  # N m; assumed: 30 % above warm, stiffer cold grease and seals
VISCOUS = 1e-5                        # N m s/rad; line: small, the paper's spin-down shows Coulomb dominates
FPM = 0.00508                         # m/s, exact
#: Release speeds of the four runs [FPM]; paper: four runs per case, different initial
#: speeds "to separate the traces", the EWL run at 200 FPM (assumed: 200 FPM the fastest).
RELEASE_FPM = (200.0, 175.0, 150.0, 125.0)
SAMPLE_RATE = 20.0                    # Hz; assumed: a wheel encoder read at 20 Hz (as the tests)
SPEED_NOISE_FPM = 1.5                 # FPM rms; assumed: encoder quantisation and wheel run-out


def spin_down(omega0: float, coulomb: float, viscous: float, inertia: float, time: np.ndarray) -> np.ndarray:
    """omega(t) [rad/s] of the combined Coulomb + viscous bearing, 0 after the stop (physics-notes 5)."""
    omega = (omega0 + coulomb / viscous) * np.exp(-viscous * time / inertia) - coulomb / viscous
    return np.maximum(omega, 0.0)


def stop_time(omega0: float, coulomb: float, viscous: float, inertia: float) -> float:
    """t_s = (J/B) ln(1 + B omega0 / M_c) [s] (physics-notes 5)."""
    return inertia / viscous * math.log1p(viscous * omega0 / coulomb)


def _runs(coulomb: float, rng: np.random.Generator) -> list[tuple[np.ndarray, np.ndarray]]:
    """Four runs: time from release [s] and noisy speed [FPM], cut one second after the stop."""
    runs = []
    for release in RELEASE_FPM:
        omega0 = release * FPM / RADIUS
        end = stop_time(omega0, coulomb, VISCOUS, INERTIA) + 1.0
        time = np.arange(0.0, end, 1.0 / SAMPLE_RATE)
        speed = spin_down(omega0, coulomb, VISCOUS, INERTIA, time) * RADIUS / FPM
        speed = np.maximum(speed + rng.normal(0.0, SPEED_NOISE_FPM, time.size), 0.0)  # an encoder reads >= 0
        runs.append((time, speed))
    return runs


def write_cold(rng: np.random.Generator, folder: Path = HERE) -> Path:
    """cold.csv, the wide layout: ``time [s]``, one ``run N [rad/s]`` column per run (blank after its end)."""
    runs = _runs(COLD_COULOMB, rng)
    longest = max(runs, key=lambda r: r[0].size)[0]
    path = folder / "cold.csv"
    with path.open("w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(["time [s]"] + [f"run {k} [rad/s]" for k in range(1, len(runs) + 1)])
        for i, t in enumerate(longest):
            row = [f"{t:.2f}"]
            for time, speed in runs:
                row.append(f"{speed[i] * FPM / RADIUS:.4f}" if i < time.size else "")
            writer.writerow(row)
    return path


def write_warm(rng: np.random.Generator, folder: Path = HERE) -> Path:
    """warm.csv, the long layout: ``t [s]``, ``speed`` (surface speed in FPM), ``run``."""
    path = folder / "warm.csv"
    with path.open("w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(["t [s]", "speed", "run"])
        for k, (time, speed) in enumerate(_runs(WARM_COULOMB, rng), 1):
            for t, v in zip(time, speed):
                writer.writerow([f"{t:.2f}", f"{v:.2f}", f"warm {k}"])
    return path


def write_one_run(rng: np.random.Generator, folder: Path = HERE) -> Path:
    """spindown.csv, two columns with units in the names (``time [s]``, ``speed [rpm]``): one warm run."""
    time, speed = _runs(WARM_COULOMB, rng)[0]
    rpm = speed * FPM / RADIUS * 60.0 / (2.0 * math.pi)
    path = folder / "spindown.csv"
    with path.open("w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(["time [s]", "speed [rpm]"])
        writer.writerows([f"{t:.2f}", f"{v:.2f}"] for t, v in zip(time, rpm))
    return path


# -- the capstan test -------------------------------------------------------------------
RUSTY_COF = 0.24                      # paper: the original rusty roller
CLEANED_COF = 0.12                    # paper: after rust removal
SLACK_LBF = 1.0                       # lbf; assumed: a 1 lbf hanging weight on the slack side (4.448 N)
RUSTY_WRAPS_DEG = (90, 90, 180, 180, 270, 270)  # deg; assumed: two readings at each of three wraps
CLEANED_SLACK_LBF = (0.5, 1.0, 1.5, 2.0, 2.5)   # lbf; assumed: five weights at one 180 deg wrap
TENSION_NOISE = 0.02                  # relative rms; assumed: a spring scale read to 2 %


def write_rusty(rng: np.random.Generator, folder: Path = HERE) -> Path:
    """rusty.csv: ``T2 [lbf]``, ``T1 [lbf]``, ``wrap [deg]``, one reading per row."""
    path = folder / "rusty.csv"
    with path.open("w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(["T2 [lbf]", "T1 [lbf]", "wrap [deg]"])
        for wrap in RUSTY_WRAPS_DEG:
            tight = SLACK_LBF * math.exp(RUSTY_COF * math.radians(wrap)) * (1.0 + rng.normal(0.0, TENSION_NOISE))
            writer.writerow([f"{tight:.3f}", f"{SLACK_LBF:.3f}", wrap])
    return path


def write_cleaned(rng: np.random.Generator, folder: Path = HERE) -> Path:
    """cleaned.csv: two tension columns ``T2``, ``T1`` [lbf], all at a 180 deg wrap (given on the command line)."""
    path = folder / "cleaned.csv"
    with path.open("w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(["T2", "T1"])
        for slack in CLEANED_SLACK_LBF:
            tight = slack * math.exp(CLEANED_COF * math.pi) * (1.0 + rng.normal(0.0, TENSION_NOISE))
            writer.writerow([f"{tight:.3f}", f"{slack:.3f}"])
    return path


def main(folder: Path = HERE) -> list[Path]:
    """Write every file into ``folder`` (default: beside this script); returns their paths."""
    rng = np.random.default_rng(SEED)
    return [write(rng, folder) for write in (write_cold, write_warm, write_one_run, write_rusty, write_cleaned)]


if __name__ == "__main__":
    for written in main():
        print(f"wrote {written.relative_to(HERE.parents[1])}")
