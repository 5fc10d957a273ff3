"""Every public function and class of webline's API documents each of its parameters in
a numpydoc docstring (as python-control's ``test_docstrings.py`` checks its API).

The API checked: every name in ``webline.__all__``, and the public callables (no leading
underscore, defined in the module itself) of the modules listed in ``MODULES``: the run
call and its solvers, the scenario, results and the run's warnings. A parameter is
documented when a ``Parameters``, ``Other Parameters`` or (for a class, whose fields are
its parameters) ``Attributes`` section has an entry naming it: ``name : type`` or
``name1, name2 : type`` (numpydoc's format). A class's field declared by a webline base
class may be documented there instead (``Idler`` documents its own fields; the fields
every roller has are documented once, by ``Roller``). ``self``, ``cls``, ``*args``,
``**kwargs`` and private (underscore) parameters are not set by a reader by name and are
not required.
"""

from __future__ import annotations

import importlib
import inspect
import re

import pytest

import webline

#: Public modules whose public callables are checked besides ``webline.__all__``.
MODULES = ("webline.simulate", "webline.solvers", "webline.scenario", "webline.result", "webline.run_warnings",
           "webline.signals", "webline.progress", "webline.preparation")

_SECTIONS = ("Parameters", "Other Parameters", "Attributes")
_HEADING = re.compile(r"^\s*([A-Z][A-Za-z ]+)\s*\n\s*-{3,}\s*$", re.MULTILINE)
_ENTRY = re.compile(r"^(?P<names>\*{0,2}[A-Za-z_][A-Za-z0-9_]*(?:\s*,\s*\*{0,2}[A-Za-z_][A-Za-z0-9_]*)*)\s*(?::|$)")


def documented_parameters(docstring: str) -> set[str]:
    """Names with an entry in the docstring's Parameters, Other Parameters or Attributes sections."""
    text = inspect.cleandoc(docstring)
    headings = list(_HEADING.finditer(text))
    names: set[str] = set()
    for index, heading in enumerate(headings):
        if heading.group(1).strip() not in _SECTIONS:
            continue
        end = headings[index + 1].start() if index + 1 < len(headings) else len(text)
        for line in text[heading.end():end].splitlines():
            if not line.strip() or line.startswith((" ", "\t")):
                continue  # a description line, indented under its entry
            match = _ENTRY.match(line)
            if match:
                names.update(name.strip().lstrip("*") for name in match.group("names").split(","))
    return names


def required_parameters(obj) -> list[str]:
    """The parameters a caller sets by name: of the function, or of the class's constructor."""
    try:
        signature = inspect.signature(obj)
    except (TypeError, ValueError):  # a builtin without a signature
        return []
    return [name for name, parameter in signature.parameters.items()
            if name not in ("self", "cls") and not name.startswith("_")
            and parameter.kind not in (parameter.VAR_POSITIONAL, parameter.VAR_KEYWORD)]


def _public_api() -> dict[str, object]:
    api = {f"webline.{name}": getattr(webline, name) for name in webline.__all__}
    for module_name in MODULES:
        module = importlib.import_module(module_name)
        exported = getattr(module, "__all__", None)
        for name, value in vars(module).items():
            if name.startswith("_") or not callable(value) or getattr(value, "__module__", None) != module_name:
                continue
            if exported is not None and name not in exported:
                continue
            if inspect.isclass(value) and issubclass(value, BaseException):
                continue  # an exception's constructor is its message, documented by its class
            api[f"{module_name}.{name}"] = value
    return {name: value for name, value in sorted(api.items())
            if callable(value) and not (inspect.isclass(value) and issubclass(value, Warning))}


API = _public_api()


def test_the_check_reads_numpydoc_entries():
    """The parser finds ``a : float``, ``b, c : int`` and ``*args`` entries and ignores
    descriptions and other sections, so a missing entry is a real failure."""
    doc = """Summary.

    Parameters
    ----------
    a : float
        Text that mentions d : not an entry.
    b, c : int
    *args
        Extra.

    Returns
    -------
    e : float
    """
    assert documented_parameters(doc) == {"a", "b", "c", "args"}


def test_an_undocumented_argument_fails():
    """The check catches a function with one parameter left out of its docstring."""
    def half_documented(x, y):
        """Add.

        Parameters
        ----------
        x : float
        """
    missing = set(required_parameters(half_documented)) - documented_parameters(half_documented.__doc__)
    assert missing == {"y"}


@pytest.mark.parametrize("name", sorted(API))
def test_every_parameter_is_documented(name):
    obj = API[name]
    doc = inspect.getdoc(obj) or ""
    assert doc.strip(), f"{name} has no docstring"
    parameters = required_parameters(obj)
    documented = documented_parameters(doc)
    if inspect.isclass(obj):
        for base in obj.__mro__[1:]:
            if base.__module__.startswith("webline") and base.__doc__:
                documented |= documented_parameters(base.__doc__)
    missing = [p for p in parameters if p not in documented]
    assert not missing, f"{name}: parameters not documented in its numpydoc docstring: {missing}"
