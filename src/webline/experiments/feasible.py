"""The honest uncertainty of a fit to interval-censored thresholds: each parameter's
feasible bracket, the range in which some values of the other fitted parameters (within
their bounds) put every predicted threshold inside its measured interval (a profile of
the 0/1 likelihood; see :mod:`webline.experiments.calibrate`)."""

from __future__ import annotations

import numpy as np

from ..paths import apply


#: A threshold interval is open at its "no event" end: a prediction must exceed ``below``
#: by this fraction of the interval's width to count as inside it (at ``below`` the event
#: was seen not to happen).
OPEN_END_MARGIN = 1e-3


def _violations(line, observations, predictor, values) -> np.ndarray:
    fitted = apply(line, values)
    out = []
    for obs in observations:
        pred = predictor.threshold(fitted, obs.event, obs.roller, obs.variable)
        floor = obs.below + OPEN_END_MARGIN * (obs.above - obs.below)
        out.append(max(0.0, floor - pred) / obs.scale + max(0.0, pred - obs.above) / obs.scale)
    return np.array(out)


def feasible_brackets(line, parameters, observations, predictor, best, points):
    """For each parameter: the lowest and highest value at which the others (re-fitted on
    the hinge violations) can put every prediction inside its interval. Walks out from
    the best fit in growing steps (the first of ``1 / points`` of the bound range) until
    infeasible or at a bound, then bisects the edge."""
    from scipy.optimize import least_squares

    tolerance = 1e-9
    feasible_points = []

    def feasible(j, value, start):
        others = [p for k, p in enumerate(parameters) if k != j]
        fixed = {parameters[j].path: value}
        if not others:
            return bool(np.all(_violations(line, observations, predictor, fixed) <= tolerance)), fixed
        lo = np.array([p.lower for p in others])
        sp = np.array([p.upper - p.lower for p in others])
        u0 = np.clip((np.array([start[p.path] for p in others]) - lo) / sp, 0, 1)

        def vals(u):
            return {**fixed, **{p.path: float(a + s * x) for p, a, s, x in zip(others, lo, sp, u)}}

        if np.all(_violations(line, observations, predictor, vals(u0)) <= tolerance):
            return True, vals(u0)
        fit = least_squares(lambda u: _violations(line, observations, predictor, vals(u)), u0,
                            bounds=(0.0, 1.0), diff_step=1e-7, xtol=1e-14, ftol=1e-15, gtol=1e-15)
        return bool(np.all(fit.fun <= tolerance)), vals(fit.x)

    brackets = {}
    for j, p in enumerate(parameters):
        centre = best[p.path]
        ok, found = feasible(j, centre, best)
        if not ok:
            brackets[p.path] = None
            continue
        feasible_points.append(found)
        edges = []
        for sense, bound in ((-1.0, p.lower), (1.0, p.upper)):
            inside, start = centre, found
            step = (p.upper - p.lower) / max(points, 2)
            outside = None
            while True:
                trial = min(max(inside + sense * step, p.lower), p.upper)
                ok, new = feasible(j, trial, start)
                if not ok:
                    outside = trial
                    break
                inside, start = trial, new
                feasible_points.append(new)
                if trial == bound:
                    break
                step *= 2.0
            if outside is not None:
                for _ in range(14):
                    middle = 0.5 * (inside + outside)
                    ok, new = feasible(j, middle, start)
                    if ok:
                        inside, start = middle, new
                        feasible_points.append(new)
                    else:
                        outside = middle
            edges.append(inside)
        brackets[p.path] = (float(edges[0]), float(edges[1]))
    return brackets, feasible_points
