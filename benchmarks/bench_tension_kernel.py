"""The full line (examples/full-line) with its draw and winder under tension control, on the
general and on the generated kernel, beside the EWL start-up.

nip 10 runs a tension_trim on load cell 8 (given a 20 ms filter), rewind 13 a winder_tension
(hyperbolic taper 0.3 on the computed diameter). Interleaved, best of N each; prints both
kernels' speed, their ratio and each one's speed per state against the EWL's, and whether the
two kernels' states are bit-identical.

Run: python benchmarks/bench_tension_kernel.py [duration_s] [repeats]   (defaults 30, 3)
"""
import dataclasses
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_engine import full_line_scenario, state_rate
from webline import simulate, TensionTrim, WinderTension
from webline.examples.ewl import ewl_line, ewl_startup_scenario
from webline.compile import compile_line
from webline.kernel.specialise import specialisable

duration = float(sys.argv[1]) if len(sys.argv) > 1 else 30.0
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
LBF = 4.4482216152605
line, scenario = full_line_scenario("none", duration=duration)
elements = [dataclasses.replace(e, time_constant=0.02) if e.name == "load cell 8" else e for e in line.elements]
line = dataclasses.replace(line, elements=elements)
control = dict(scenario.control)
control["nip 10"] = TensionTrim(load_cell="load cell 8", kp_tension=2.7e-4, ki_tension=1.35e-3, kp=8.0, ki=600.0,
                                setpoint=25 * LBF, speed_ratio=1.0006)
control["rewind 13"] = WinderTension(tension=16 * LBF, taper=0.3, diameter="computed")
scenario = dataclasses.replace(scenario, control=control)
c = compile_line(line, scenario)
print("specialisable:", specialisable(c.ri, c.si, c.gp, c.di, c.y0.shape[0]), "states:", c.y0.shape[0])
ewl, ewl_sc = ewl_line(), ewl_startup_scenario(dt=1e-4, duration=duration, output_interval=0.01)
runs = {"ewl": ("specialised", ewl, ewl_sc), "tension general": ("general", line, scenario),
        "tension generated": ("specialised", line, scenario)}
for key, (kernel, l, s) in runs.items():  # compile / load
    os.environ["WEBLINE_KERNEL"] = kernel
    simulate(l, dataclasses.replace(s, duration=10.0))
best = {}
for _ in range(repeats):
    for key, (kernel, l, s) in runs.items():
        os.environ["WEBLINE_KERNEL"] = kernel
        r = simulate(l, s)
        if key not in best or r.statistics.wall_time < best[key].statistics.wall_time:
            best[key] = r
same = np.array_equal(best["tension general"].states, best["tension generated"].states)
print("bit-identical general vs generated:", same)
rates = {k: state_rate(r) for k, r in best.items()}
for k, (sps, n, per) in rates.items():
    print(f"{k}: {best[k].statistics.steps} steps in {best[k].statistics.wall_time:.3f} s = "
          f"{sps / 1e6:.3f} M steps/s x {n} states = {per / 1e6:.2f} M state-steps/s")
print(f"generated / general: {rates['tension generated'][0] / rates['tension general'][0]:.2f}x steps/s")
per_state = {k: rates[f"tension {k}"][2] / rates["ewl"][2] for k in ("general", "generated")}
print(f"per state vs EWL: general {per_state['general']:.2f}, generated {per_state['generated']:.2f}")
