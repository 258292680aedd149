"""One problem found in a scenario: what, where, and how it is reported."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Issue"]


@dataclass(frozen=True)
class Issue:
    """A problem of a scenario file.

    :ivar element: the offending element: an individual's name, a term, a line.
    :ivar message: what is wrong and what is expected (value, unit).
    :ivar prop: the property concerned (``pp:mass``), for de-duplicating SHACL and model checks.
    """

    element: str
    message: str
    prop: str | None = None

    def line(self, source: str) -> str:
        """The one-line form ``file: element: message``."""
        return f"{source}: {self.element}: {self.message}"
