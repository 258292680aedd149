"""The PDDL export reads back in Unified Planning unchanged, with UP's default name checks on."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import physplan
import pytest
from physplan.knowledge.pddl_export import domain_text, pddl_names, problem_text


@pytest.mark.parametrize("name", sorted(physplan.bundled_scenarios()))
def test_every_bundled_scenario_reads_back_in_up(name: str, read_up: Callable[..., Any]) -> None:
    scenario = physplan.load_scenario(name)
    domain, problem = scenario.domain, scenario.problem
    names = pddl_names(domain, problem)
    up = read_up(domain_text(domain, problem), problem_text(problem, domain))
    # objects and actions (what plans mention) keep physplan's names; the clashing type is renamed
    assert sorted(o.name for o in up.all_objects) == sorted(o.name for o in problem.objects)
    assert sorted(a.name for a in up.actions) == sorted(a.name for a in domain.actions)
    assert sorted(f.name for f in up.fluents) == sorted(p.name for p in domain.predicates)
    assert names.type("robot") == "robot-type"
    assert up.object("robot").type.name == "robot-type"
    assert len(up.explicit_initial_values) == len(problem.init)
    (goal,) = up.goals
    if len(problem.goal) > 1:  # any of the goal atoms: a disjunction
        assert goal.is_or()
        assert len(goal.args) == len(problem.goal)
    else:  # one path reaches the goal: the atom itself
        assert goal.is_fluent_exp()
    for schema in domain.actions:
        action = up.action(schema.name)
        assert [p.name for p in action.parameters] == [p.name.lstrip("?") for p in schema.parameters]
        assert len(action.effects) == len(schema.add) + len(schema.delete)


def test_the_unrenamed_export_is_what_up_refused(read_up: Callable[..., Any]) -> None:
    """Without the renaming UP stops at the object named like its type (what users met first)."""
    from physplan.knowledge.pddl_export import PddlNames
    from unified_planning.exceptions import UPProblemDefinitionError

    scenario = physplan.load_scenario("two-rooms")
    identity = PddlNames()
    with pytest.raises(UPProblemDefinitionError, match="Name robot already defined"):
        read_up(
            domain_text(scenario.domain, scenario.problem, names=identity),
            problem_text(scenario.problem, scenario.domain, names=identity),
        )
