"""Errors webline raises: each names where the problem is and what to do instead."""

from __future__ import annotations


class WeblineError(Exception):
    """Base class of every error webline raises on purpose."""


class WeblineWarning(UserWarning):
    """Base class of the warnings webline gives: the run went, but a result may not mean
    what its inputs seem to ask (the command line prints each once, as one line)."""


class LineDefinitionError(WeblineError, ValueError):
    """A line or scenario parameter is missing, out of range or inconsistent.

    Parameters
    ----------
    element : str
        Name of the element (or ``"scenario"``, ``"web"``, ``"line"``) at fault.
    field : str
        The field of that element.
    expected : str
        What a valid value looks like.
    value : object, optional
        The value that was given.
    """

    def __init__(self, element: str, field: str, expected: str, value: object = None):
        self.element = element
        self.field = field
        self.expected = expected
        self.value = value
        given = "" if value is None else f", got {value!r}"
        super().__init__(f"{element}: field '{field}': {expected}{given}")


class SimulationError(WeblineError, RuntimeError):
    """The integration stopped: NaN, divergence, an empty unwind roll or a dancer on its stop.

    Parameters
    ----------
    message : str
        Full explanation with the time, the element and a suggested fix.
    time : float
        Simulated time [s] at which the run stopped.
    element : str
        Name of the element where the failure was detected.
    partial : object, optional
        The :class:`~webline.result.Result` up to the failure, for inspection.
    """

    def __init__(self, message: str, time: float, element: str, partial: object = None):
        self.time = time
        self.element = element
        self.partial = partial
        super().__init__(message)
