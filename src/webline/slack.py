"""Slack spans in a run's result: when each span went slack and taut again, and how much
slack it held (physics-notes 10; docs/models.md "Slack spans and the Kelvin-Voigt web").

A span's state is its virtual tension z (tension ``max(z, 0)``, slack length
``S = max(-z, 0) L / EA``), so a slack interval is where ``z < 0``. Its ends are located
between samples by linear interpolation of z, which is smooth on either side of zero:
the located times carry an error of order (sample interval)^2 z'' / z', far below the
sample interval itself. The summary (``summary.json`` ``"slack"``, the terminal summary
of ``webline run``) lists these events.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .kernel import layout as K


def _crossing(t0: float, t1: float, z0: float, z1: float) -> float:
    """Where the straight line through (t0, z0) and (t1, z1) meets z = 0."""
    if z1 == z0:
        return t1
    return t0 + (t1 - t0) * z0 / (z0 - z1)


def slack_events(result) -> list[dict[str, Any]]:
    """Each interval during which a span was slack, in time order per span, of a
    :class:`~webline.result.Result` (not imported here: ``Result.slack_events`` calls this).

    Returns
    -------
    list of dict
        ``span``, ``slack at [s]`` (the run's start if it began slack), ``taut at [s]``
        (None if it was still slack at the end) and ``max slack [m]`` (the largest slack
        length S over the samples of the interval).
    """
    c = result.compiled
    time = result.time
    events: list[dict[str, Any]] = []
    for k, name in enumerate(c.span_names):
        z = result.states[:, c.si[k, K.SI_TENSION]]
        slack = result.span_outputs[:, k, K.SO_SLACK]
        is_slack = z < 0.0
        if not is_slack.any():
            continue
        r = 0
        n = len(time)
        while r < n:
            if not is_slack[r]:
                r += 1
                continue
            start = r
            while r < n and is_slack[r]:
                r += 1
            end = r  # first taut sample after the interval, or n
            went = float(time[0]) if start == 0 else _crossing(time[start - 1], time[start], z[start - 1], z[start])
            back = None if end == n else _crossing(time[end - 1], time[end], z[end - 1], z[end])
            events.append({"span": name, "slack at [s]": went, "taut at [s]": back,
                           "max slack [m]": float(np.max(slack[start:end]))})
    return events


def slack_summary(result) -> dict[str, Any]:
    """The ``"slack"`` block of ``summary.json``: the events and per span the time spent
    slack and the largest slack length."""
    events = slack_events(result)
    spans: dict[str, dict[str, float]] = {}
    end = float(result.time[-1])
    for event in events:
        entry = spans.setdefault(event["span"], {"events": 0, "time slack [s]": 0.0, "max slack [m]": 0.0})
        entry["events"] += 1
        back = event["taut at [s]"] if event["taut at [s]"] is not None else end
        entry["time slack [s]"] += back - event["slack at [s]"]
        entry["max slack [m]"] = max(entry["max slack [m]"], event["max slack [m]"])
    return {"events": events, "spans": spans}


__all__ = ["slack_events", "slack_summary"]
