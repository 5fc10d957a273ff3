"""A web line: the ordered path of rollers and spans the web follows."""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from typing import Mapping, Sequence

from .elements import ELEMENT_KINDS, Dancer, LinearDancer, Rewind, Roller, Span, Unwind, Web
from .errors import LineDefinitionError
from .guards import check_line


@dataclass(frozen=True)
class Line:
    """An ordered web path: roller, span, roller, span, ..., roller.

    Roller ``n`` (1-based, as in the paper) is followed by span ``n``. The last roller
    either is a rewind or ends the section: its downstream tension is then a
    boundary input of the scenario (``exit_tension``).

    Parameters
    ----------
    web : Web
        The web material.
    elements : sequence of Roller and Span
        In web-path order, starting and ending with a roller.
    name : str
        A label for reports.
    sources : mapping of str to str
        Provenance of values, by field path (a line file's ``sources`` tables); written
        to a run's summary.json. Not part of the line's equality.
    """

    web: Web
    elements: Sequence[Roller | Span]
    name: str = "line"
    sources: Mapping[str, str] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "elements", tuple(self.elements))
        if not isinstance(self.web, Web):
            raise LineDefinitionError("line", "web", "must be a Web (the web material is missing)", self.web)
        if len(self.elements) < 3:
            raise LineDefinitionError(
                "line", "elements", "needs at least roller, span, roller", len(self.elements)
            )
        seen: set[str] = set()
        for index, element in enumerate(self.elements):
            if not isinstance(element, (Roller, Span)):
                raise LineDefinitionError(
                    f"element {index + 1}", "kind",
                    f"must be one of {sorted(ELEMENT_KINDS)}", type(element).__name__,
                )
            if element.name in seen:
                raise LineDefinitionError(element.name, "name", "must be unique in the line", element.name)
            seen.add(element.name)
            expect_roller = index % 2 == 0
            if expect_roller and not isinstance(element, Roller):
                previous = self.elements[index - 1].name if index else "the start of the line"
                raise LineDefinitionError(
                    element.name, "kind",
                    f"a span must be followed by a roller; '{previous}' is already a span",
                )
            if not expect_roller and not isinstance(element, Span):
                raise LineDefinitionError(
                    self.elements[index - 1].name, "next element",
                    f"a roller needs a span after it before the next roller, found {element.kind} "
                    f"'{element.name}'",
                )
        if isinstance(self.elements[-1], Span):
            raise LineDefinitionError(
                self.elements[-1].name, "next element",
                "the line must end with a roller (the section's last roller), not a span",
            )
        rollers = self.rollers
        for position, roller in enumerate(rollers):
            if isinstance(roller, Unwind) and position != 0:
                raise LineDefinitionError(roller.name, "kind", "an unwind must be the first roller")
            if isinstance(roller, Rewind) and position != len(rollers) - 1:
                raise LineDefinitionError(roller.name, "kind", "a rewind must be the last roller")
            if isinstance(roller, (Dancer, LinearDancer)) and position in (0, len(rollers) - 1):
                raise LineDefinitionError(roller.name, "kind", "a dancer needs spans on both sides")
            has_both_spans = 0 < position < len(rollers) - 1
            if has_both_spans and roller.wrap is None:
                raise LineDefinitionError(
                    roller.name, "wrap", "is required on a roller with spans on both sides (0 < wrap < 2 pi)"
                )
        check_line(self)  # printable names, plausibility bounds (webline.guards)

    @property
    def rollers(self) -> tuple[Roller, ...]:
        """Rollers in web order; ``rollers[0]`` is the paper's roller 1."""
        return tuple(e for e in self.elements if isinstance(e, Roller))

    @property
    def spans(self) -> tuple[Span, ...]:
        """Spans in web order; ``spans[0]`` is span 1 (roller 1 to roller 2)."""
        return tuple(e for e in self.elements if isinstance(e, Span))

    def span_EA(self, span: Span) -> float:
        """Axial stiffness of a span [N]: its own, or the web's."""
        return self.web.EA if span.EA is None else span.EA

    def element(self, name: str) -> Roller | Span:
        """The element called ``name``; an unknown name suggests close matches."""
        for element in self.elements:
            if element.name == name:
                return element
        names = [e.name for e in self.elements]
        close = difflib.get_close_matches(name, names, n=3)
        hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
        raise LineDefinitionError("line", "element name", f"no element called {name!r}{hint}")

    def roller_index(self, name: str) -> int:
        """0-based position of the roller called ``name`` among the rollers."""
        element = self.element(name)
        if not isinstance(element, Roller):
            raise LineDefinitionError(name, "kind", "must name a roller, not a span")
        return self.rollers.index(element)

    # -- display: a summary line and a notebook table, not the dataclass repr (webline.report.notebook)
    def __repr__(self) -> str:
        from .report.notebook import line_repr

        return line_repr(self)

    def _repr_html_(self) -> str:
        from .report.notebook import line_html

        return line_html(self)
