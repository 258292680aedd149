"""What a study found, per configuration: choice shares with 95 % Wilson intervals, cost quartiles, failures, flips.

The summary is a pure function of the study's plan and its run records:
the same runs give the same summary whatever executed them and in what order.
A *configuration* here is a group of runs that differ only by seed and
perturbation sample (:meth:`~physplan.study.plan.RunConfiguration.group`).
For each one and each μ:

- each plan's *share*: the fraction of runs (with a report) in which it was
  chosen, with the 95 % Wilson score interval of that proportion;
- the median, interquartile range (numpy's linear percentiles) and coefficient of variation of each plan's
  cost components (the paper's C_p and C_m) over the runs in which it was
  feasible, and of its score (α) at that μ;
- failures: for each plan, how many runs it was infeasible in, by the status
  of its first action that failed (``no-path``, ``too-heavy``, ...); and how
  many runs ended in an error;
- the μ at which the choice flips: between two consecutive μ values of the
  study at which different plans are chosen most often, the μ where the two
  plans' shares cross (linear interpolation).
"""

from __future__ import annotations

import itertools
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np

from physplan.pipeline.intervals import Z95, wilson_interval
from physplan.study.plan import StudyPlan

__all__ = ["SUMMARY_SCHEMA_VERSION", "Z95", "quartiles", "summarise", "wilson_interval"]

SUMMARY_SCHEMA_VERSION = 1
"""Version of the shape of ``summary.json``."""

_EXECUTION = ("executor", "workers", "address")


def quartiles(values: Iterable[float]) -> dict[str, float | int | None] | None:
    """``{"n", "median", "q1", "q3", "iqr", "mean", "cv"}`` of ``values``; None when there are none.

    Linear percentiles; ``cv`` is the coefficient of variation, the sample
    standard deviation over the mean (None for fewer than two values or a zero
    mean): how far one run's cost may be from another's, the figure that says
    whether a single run can be quoted.
    """
    data = np.asarray(list(values), dtype=float)
    if data.size == 0:
        return None
    q1, median, q3 = (float(q) for q in np.percentile(data, [25, 50, 75]))
    mean = float(data.mean())
    cv = float(data.std(ddof=1) / abs(mean)) if data.size > 1 and mean != 0 else None
    return {"n": int(data.size), "median": median, "q1": q1, "q3": q3, "iqr": q3 - q1, "mean": mean, "cv": cv}


def _plan_text(plan: Mapping[str, Any]) -> str:
    return " ".join(str(action["action"]) for action in plan["actions"])


def _failure(plan: Mapping[str, Any]) -> str:
    for action in plan["actions"]:
        if action["status"] not in ("solved", "skipped"):
            return str(action["status"])
    return "infeasible"


def _flips(by_mu: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Where the most often chosen plan changes between consecutive μ values."""
    modal: list[tuple[float, int, dict[int, float]]] = []
    for entry in by_mu:
        if entry["mu"] is None or not entry["plans"]:
            continue
        shares = {plan["id"]: plan["share"] for plan in entry["plans"] if plan["share"] is not None}
        if not shares:
            continue
        top = max(shares.values())
        leaders = [plan_id for plan_id, share in shares.items() if share == top]
        if len(leaders) == 1 and top > 0:
            modal.append((float(entry["mu"]), leaders[0], shares))
    flips = []
    for (mu_a, plan_a, shares_a), (mu_b, plan_b, shares_b) in itertools.pairwise(modal):
        if plan_a == plan_b:
            continue
        before = shares_a.get(plan_a, 0.0) - shares_a.get(plan_b, 0.0)
        after = shares_b.get(plan_a, 0.0) - shares_b.get(plan_b, 0.0)
        crossing = mu_a + (mu_b - mu_a) * before / (before - after) if before != after else (mu_a + mu_b) / 2
        flips.append({"from": plan_a, "to": plan_b, "between": [mu_a, mu_b], "mu": crossing})
    return flips


def _group_summary(fields: Mapping[str, Any], records: Sequence[Mapping[str, Any]], expected: int) -> dict[str, Any]:
    reports = [record["report"] for record in records if record.get("report") is not None]
    errors = Counter(str(record["error"]) for record in records if record.get("error"))
    # The cost model's parameters (μ) vary across by_mu: the schema is kept without them.
    schema = {k: v for k, v in reports[0]["cost"].items() if k != "parameters"} if reports else None
    names = [component["name"] for component in schema["components"]] if schema else []
    plans: dict[int, dict[str, Any]] = {}
    totals: dict[int, dict[str, list[float]]] = {}
    failures: dict[int, Counter[str]] = {}
    for report in reports:
        for plan in report["plans"]:
            plan_id = int(plan["id"])
            if plan_id not in plans:
                plans[plan_id] = {"id": plan_id, "plan": _plan_text(plan)}
                totals[plan_id] = {name: [] for name in names}
                failures[plan_id] = Counter()
            if plan["feasible"]:
                for name in names:
                    value = plan["costs"].get(name)
                    if value is not None:
                        totals[plan_id][name].append(float(value))
            else:
                failures[plan_id][_failure(plan)] += 1
    order = sorted(plans)
    plan_entries = []
    for plan_id in order:
        entry = dict(plans[plan_id])
        entry["feasible"] = len(reports) - sum(failures[plan_id].values())
        entry["costs"] = {name: quartiles(totals[plan_id][name]) for name in names}
        entry["failures"] = dict(sorted(failures[plan_id].items()))
        plan_entries.append(entry)
    by_mu = []
    rankings = [record["rankings"] for record in records if record.get("report") is not None]
    for index in range(len(rankings[0]) if rankings else 0):
        chosen = Counter(ranks[index]["best"] for ranks in rankings)
        runs = len(rankings)
        entries = []
        for plan_id in order:
            wins = chosen.get(plan_id, 0)
            interval = wilson_interval(wins, runs)
            scores = [ranks[index]["scores"].get(str(plan_id)) for ranks in rankings]
            entries.append(
                {
                    "id": plan_id,
                    "best": wins,
                    "share": wins / runs if runs else None,
                    "low": interval[0] if interval else None,
                    "high": interval[1] if interval else None,
                    "score": quartiles(score for score in scores if score is not None),
                }
            )
        by_mu.append({"mu": rankings[0][index]["mu"], "runs": runs, "none": chosen.get(None, 0), "plans": entries})
    return {
        "group": fields["group"],
        "scenario": fields["scenario"],
        "grid": list(fields["grid"]),
        "physics": fields["physics"],
        "motion": fields["motion"],
        "cost": fields["cost"],
        "planner": fields["planner"],
        "perturb": [list(pair) for pair in fields["perturb"]],
        "configuration": {key: value for key, value in fields.items() if key != "group"},
        "planned": expected,
        "runs": len(reports),
        "errors": sum(errors.values()),
        "error_messages": dict(sorted(errors.items())),
        "cost_schema": schema,
        "plans": plan_entries,
        "by_mu": by_mu,
        "flips": _flips(by_mu),
    }


def summarise(plan: StudyPlan, records: Mapping[str, Mapping[str, Any]]) -> dict[str, Any]:
    """The summary of ``plan`` from its run ``records`` (by key); runs not yet recorded are counted as missing.

    :returns: the JSON form written to ``summary.json`` (documented in the studies page).
    """
    groups: dict[str, dict[str, Any]] = {}
    members: dict[str, list[Mapping[str, Any]]] = {}
    expected: Counter[str] = Counter()
    for task in plan.tasks:
        group = task.configuration.group
        if group not in groups:
            groups[group] = {"group": group, **task.configuration.group_fields()}
            members[group] = []
        expected[group] += 1
        record = records.get(task.key)
        if record is not None:
            members[group].append(record)
    configurations = [_group_summary(groups[g], members[g], expected[g]) for g in groups]
    finished = sum(len(found) for found in members.values())
    return {
        "schema_version": SUMMARY_SCHEMA_VERSION,
        "study": plan.study.model_dump(mode="json", exclude=set(_EXECUTION)),
        "runs": {
            "planned": len(plan.tasks),
            "finished": finished,
            "errors": sum(c["errors"] for c in configurations),
            "missing": len(plan.tasks) - finished,
        },
        "configurations": configurations,
    }
