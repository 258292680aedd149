"""The PDDL knowledge source: a domain file and a problem file become a task-level Scenario."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from physplan.errors import PhysplanError, ScenarioError
from physplan.models import Override, Scenario

from physplan_pddl.reader import domain_name, parse_domain, parse_problem, problem_domain_name, read_file

__all__ = ["PddlKnowledgeSource", "refuse_overrides"]


def refuse_overrides(path: Path, overrides: Sequence[Override]) -> None:
    """:raises ScenarioError: if there are overrides: a PDDL problem is task level only."""
    if overrides:
        given = " ".join(f"--set {o}" for o in overrides)
        raise ScenarioError(
            f"cannot apply {given}: a PDDL problem is task level only, it has no physical properties to override",
            source=str(path),
        )


class PddlKnowledgeSource:
    """Reads PDDL (STRIPS, typing, negative preconditions, ``or`` goals) at the task level.

    The scenario has no :class:`~physplan.World` (``world`` is None): PDDL
    describes only the task level, so it can be planned but not played out in physics.
    """

    def can_load(self, path: Path) -> bool:
        """Whether ``path`` ends in ``.pddl``."""
        return Path(path).suffix.lower() == ".pddl"

    def load(self, path: Path, overrides: Sequence[Override] = ()) -> Scenario:
        """Read a problem file and the domain it names.

        The domain is ``domain.pddl`` in the same folder, or else the one
        ``.pddl`` file there whose ``(define (domain NAME))`` matches the
        problem's ``(:domain NAME)``.

        :param overrides: refused: PDDL has no physical properties to override.
        :raises ScenarioError: naming the file, the line and the cause.
        """
        path = Path(path)
        refuse_overrides(path, overrides)
        text = read_file(path)
        if domain_name(text, str(path)) is not None:
            raise ScenarioError(
                "is a domain file; give the problem file (its domain is found beside it) "
                "or both: 'physplan plans DOMAIN.pddl PROBLEM.pddl'",
                source=str(path),
            )
        wanted = problem_domain_name(text, str(path))
        if wanted is None:
            raise ScenarioError("expected '(define (problem NAME) ...)'", source=str(path))
        return self.load_pair(self.find_domain(path, wanted), path)

    def find_domain(self, problem: Path, name: str) -> Path:
        """The domain file for ``problem`` whose domain is called ``name``.

        :raises ScenarioError: if there is none beside the problem.
        """
        folder = Path(problem).parent
        beside = folder / "domain.pddl"
        candidates = [beside] if beside.is_file() else []
        candidates += sorted(p for p in folder.glob("*.pddl") if p != beside and p != Path(problem))
        for candidate in candidates:
            try:
                found = domain_name(read_file(candidate), str(candidate))
            except PhysplanError:
                continue
            if found == name:
                return candidate
        if beside.is_file():
            return beside  # names differ: load_pair reports the mismatch with its line
        raise ScenarioError(
            f"no domain file for domain {name!r} beside it (looked for domain.pddl and *.pddl in {folder})",
            source=str(problem),
        )

    def load_pair(self, domain: Path, problem: Path) -> Scenario:
        """Read ``domain`` and ``problem`` (the two-file form).

        :raises ScenarioError: naming the file, the line and the cause.
        :raises DomainError: for a domain that breaks the model's invariants.
        """
        domain, problem = Path(domain), Path(problem)
        parsed_domain = parse_domain(read_file(domain), str(domain))
        parsed_problem = parse_problem(read_file(problem), str(problem), parsed_domain)
        return Scenario(
            id=parsed_problem.name,
            source=str(problem),
            knowledge="pddl",
            world=None,
            domain=parsed_domain,
            problem=parsed_problem,
            description=f"PDDL problem {parsed_problem.name} of domain {parsed_domain.name}",
        )

    def validate(self, path: Path, overrides: Sequence[Override] = ()) -> list[str]:
        """Every problem found reading ``path`` (the reader stops at the first one), or []."""
        refuse_overrides(Path(path), overrides)
        try:
            self.load(Path(path))
        except PhysplanError as exc:
            return [str(exc)]
        return []
