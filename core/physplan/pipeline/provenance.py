"""How a run was made: the scenario file's digest and the machine's facts (:class:`~physplan.Provenance`).

The digest is part of the reproducible result (the same file gives the same
hash anywhere); the provenance is not (another machine, a newer library, a
later start). ``physplan.run`` records both; a study can record the same with
:func:`collect_provenance`.
"""

from __future__ import annotations

import datetime
import hashlib
import importlib.metadata
import platform
import re
from collections.abc import Iterable
from pathlib import Path

from physplan.models import ComponentInfo, Provenance

__all__ = ["collect_provenance", "library_versions", "scenario_digest"]

_NAME = re.compile(r"^\s*([A-Za-z0-9][A-Za-z0-9._-]*)")
_EXTRA = re.compile(r"""extra\s*==""")


def scenario_digest(source: str | Path) -> str:
    """SHA-256 (hex) of the scenario file ``source`` (a path or a bundled name); '' if it is no file."""
    from physplan.errors import ScenarioError
    from physplan.knowledge.load import resolve_scenario

    try:
        path = resolve_scenario(source)
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except (ScenarioError, OSError):
        return ""


def _requirements(distribution: str) -> list[str]:
    """Names of the libraries ``distribution`` requires, extras left out."""
    try:
        required = importlib.metadata.requires(distribution) or []
    except importlib.metadata.PackageNotFoundError:
        return []
    names = []
    for requirement in required:
        marker = requirement.partition(";")[2]
        match = _NAME.match(requirement)
        if match and not _EXTRA.search(marker):
            names.append(match.group(1))
    return names


def library_versions(distributions: Iterable[str]) -> tuple[tuple[str, str], ...]:
    """(library, version) of everything ``distributions`` require that is installed, sorted by name.

    For physplan itself that is pymunk, pybullet, ompl, rdflib, pyshacl,
    numpy, pydantic, pluggy, click, rich, matplotlib, pddl; a third-party
    plugin's distribution adds its own engines.
    """
    found: dict[str, str] = {}
    for distribution in distributions:
        for name in _requirements(distribution):
            key = name.lower().replace("_", "-")
            if key in found:
                continue
            try:
                found[key] = importlib.metadata.version(name)
            except importlib.metadata.PackageNotFoundError:  # a requirement under a marker that does not apply
                continue
    return tuple(sorted(found.items()))


def collect_provenance(
    components: Iterable[ComponentInfo], *, source: str = "", started: datetime.datetime | None = None
) -> Provenance:
    """The provenance of a run made with ``components`` from the scenario file ``source``.

    :param started: when the run started (default: now), recorded in ISO 8601 with the UTC offset.
    """
    from physplan._version import __version__

    moment = started or datetime.datetime.now(datetime.UTC)
    distributions = ["physplan", *sorted({c.distribution for c in components if c.distribution} - {"physplan"})]
    return Provenance(
        physplan=__version__,
        python=f"{platform.python_implementation()} {platform.python_version()}",
        platform=platform.platform(),
        libraries=library_versions(distributions),
        source=source,
        started=moment.astimezone().isoformat(timespec="seconds"),
    )
