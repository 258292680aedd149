"""What the conformance kits share: checks by name, run one at a time or all of them."""

from __future__ import annotations

import unittest
from typing import ClassVar

__all__ = ["ConformanceKit"]


class ConformanceKit:
    """A set of named checks (``check_NAME`` methods) that a component must pass.

    Subclasses list their checks in :attr:`CHECKS`, in the order ``run_all`` runs them.
    """

    CHECKS: ClassVar[tuple[str, ...]] = ()

    def run(self, check: str) -> None:
        """Run one check by name (one of :attr:`CHECKS`).

        :raises AssertionError: when the component violates the contract.
        :raises unittest.SkipTest: when the check cannot run here.
        :raises ValueError: for an unknown check.
        """
        if check not in self.CHECKS:
            raise ValueError(f"unknown conformance check {check!r}; checks: {', '.join(self.CHECKS)}")
        getattr(self, f"check_{check}")()

    def run_all(self) -> list[str]:
        """Run every check; returns the names of the skipped ones.

        :raises AssertionError: at the first violated check.
        """
        skipped = []
        for check in self.CHECKS:
            try:
                self.run(check)
            except unittest.SkipTest:
                skipped.append(check)
        return skipped
