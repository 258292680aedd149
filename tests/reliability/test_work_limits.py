"""All work is bounded: a request beyond a documented limit is one line, exit 2, before the work; limits can be raised.

The issue's examples: ``sim --substep 1e-300``, ``sim --seconds
3600 --substep 1e-6``, ``run -o physics.substep=1e-12``, ``plans --count
--horizon 10**30``, ``--extra-levels 100000000``, an action of six
parameters over forty objects, ``study --seeds 1-3000000``. Numbers at the
edges of each limit (hypothesis) are refused exactly when they pass it, and
``PHYSPLAN_LIMIT_<NAME>`` moves the limit.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from physplan import work_limits
from physplan.work_limits import LIMITS

SIX = """(define (domain six) (:requirements :strips :typing) (:types thing)
 (:predicates (done ?a ?b ?c ?d ?e ?f - thing) (ready))
 (:action act :parameters (?a ?b ?c ?d ?e ?f - thing) :precondition (ready) :effect (done ?a ?b ?c ?d ?e ?f)))
"""
SIX_PROBLEM = (
    "(define (problem p) (:domain six) (:objects "
    + " ".join(f"o{i}" for i in range(40))
    + " - thing) (:init (ready)) (:goal (done o1 o2 o3 o4 o5 o6)))"
)


@pytest.mark.parametrize(
    ("args", "limit"),
    [
        (("sim", "two-rooms", "--force", "10,0", "--seconds", "1", "--substep", "1e-300"), "sim_substeps"),
        (("sim", "two-rooms", "--force", "10,0", "--seconds", "3600", "--substep", "1e-6"), "sim_substeps"),
        (("run", "two-rooms", "-q", "-o", "physics.substep=1e-12"), "substeps_per_action"),
        (("run", "two-rooms", "-q", "--budget", "1000000000000000"), "propagations"),
        (("plans", "two-rooms", "--count", "--horizon", str(10**30)), "graph_levels"),
        (("plans", "two-rooms", "--extra-levels", "100000000"), "graph_levels"),
        (("plans", "six.pddl", "six-problem.pddl"), "ground_actions"),
        (("study", "two-rooms", "--seeds", "1-3000000", "--out", "s", "-q"), "runs"),
        (("study", "two-rooms", "--seeds", "1-10000000000000000000000", "--out", "s", "-q"), "runs"),
        (("bench", "two-rooms", "--seeds", "1-3000000", "--out", "b.log"), "runs"),
    ],
    ids=["sim-1e-300", "sim-3600s-1e-6", "run-substep-1e-12", "run-budget-1e15", "count-horizon-1e30",
         "extra-levels-1e8", "ground-6-params-40-objects", "study-3e6-seeds", "study-1e22-seeds", "bench-3e6-seeds"],
)  # fmt: skip
def test_the_issues_requests_are_refused_before_the_work(
    physplan_cli: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, args: tuple[str, ...], limit: str
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "six.pddl").write_text(SIX)
    (tmp_path / "six-problem.pddl").write_text(SIX_PROBLEM)
    proc = physplan_cli(*args)
    assert proc.exit_code == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert f"raise it with PHYSPLAN_LIMIT_{limit.upper()}=N" in lines[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["six-problem.pddl", "six.pddl"]  # nothing written


def test_a_limit_can_be_raised_and_lowered(physplan_cli: Any, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("PHYSPLAN_LIMIT_GRAPH_LEVELS", "4")
    refused = physplan_cli("plans", "two-rooms", "--horizon", "5")
    assert refused.exit_code == 2
    assert "--horizon 5: 5 levels, more than the limit of 4" in refused.stderr
    assert physplan_cli("plans", "two-rooms", "--horizon", "4").exit_code in (0, 1)
    monkeypatch.setenv("PHYSPLAN_LIMIT_GRAPH_LEVELS", "lots")
    bad = physplan_cli("plans", "two-rooms", "--horizon", "4")
    assert bad.exit_code == 2
    assert (
        bad.stderr == "physplan: error: PHYSPLAN_LIMIT_GRAPH_LEVELS='lots': the limit must be a positive whole number\n"
    )


@settings(max_examples=30, derandomize=True, database=None, deadline=None)
@given(
    option=st.sampled_from(["--horizon", "--extra-levels"]),
    value=st.sampled_from([0, 1, 2, 999, 1000, 1001, 10**6, 10**30]) | st.integers(0, 2000),
)
def test_levels_at_the_edges_are_refused_exactly_past_the_limit(option: str, value: int) -> None:
    from physplan.errors import WorkLimitError
    from physplan.planning.plans import bounded_limits

    limit = LIMITS["graph_levels"].value
    horizon = value if option == "--horizon" else None
    extra = value if option == "--extra-levels" else 0
    if value > limit:
        with pytest.raises(WorkLimitError, match=rf"^{option} {value}: .* more than the limit of {limit:,} "):
            bounded_limits(horizon=horizon, extra_levels=extra)
    else:
        limits = bounded_limits(horizon=horizon, extra_levels=extra)
        assert limits.max_ground_actions == LIMITS["ground_actions"].value


@settings(max_examples=30, derandomize=True, database=None, deadline=None)
@given(
    budget=st.sampled_from([None, 1, 50_000, 10**7, 10**7 + 1, 10**15]),
    substep=st.sampled_from([None, 1.0, 1 / 60, 1e-3, 1.2e-4, 1e-5, 1e-12, 1e-300]),
)
def test_action_work_at_the_edges_is_refused_exactly_past_the_limits(budget: int | None, substep: float | None) -> None:
    from physplan.errors import WorkLimitError
    from physplan.pipeline.run import check_action_work

    spent = budget if budget is not None else 50_000
    substeps = spent * 2.0 / (substep if substep is not None else 1 / 60)
    beyond = spent > LIMITS["propagations"].value or substeps > LIMITS["substeps_per_action"].value
    options = {} if substep is None else {"substep": substep}
    if beyond:
        with pytest.raises(WorkLimitError, match="more than the limit of"):
            check_action_work(budget, options)
    else:
        check_action_work(budget, options)


def test_the_documented_table_is_the_limits() -> None:
    """The module's table (the one users read) names every limit with its default."""
    doc = work_limits.__doc__ or ""
    rows = dict(re.findall(r"^\| ``(\w+)`` \| ([\d,]+) \|", doc, flags=re.M))
    assert rows == {name: f"{limit.default:,}" for name, limit in LIMITS.items()}
