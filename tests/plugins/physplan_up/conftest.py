"""Shared set-up of the Unified Planning tests: UP is a real dependency here (the ``test`` extra installs it)."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest


@pytest.fixture(scope="session")
def up_env() -> Any:
    """UP's global environment (where users register), physplan-graphplan registered, credits silenced.

    Global because UP 1.3's plan validator grounds actions in the global environment.
    """
    import physplan_up
    from unified_planning.environment import get_environment

    env = get_environment()
    env.credits_stream = None
    physplan_up.register(env)
    return env


@pytest.fixture(scope="session")
def read_up(up_env: Any) -> Callable[..., Any]:
    """``read_up(domain, problem)``: a PDDL pair (paths or texts) read by UP with its default checks, any
    warning an error."""
    from unified_planning.io import PDDLReader

    def read(domain: Path | str, problem: Path | str) -> Any:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            reader = PDDLReader(up_env)
            if isinstance(domain, Path):
                return reader.parse_problem(str(domain), str(problem))
            return reader.parse_problem_string(domain, str(problem))

    return read
