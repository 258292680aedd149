"""Studies: a ranking as a measured distribution over seeds, parameters and components.

One run's ranking is a sample (sampling-based motion planning is random); a
study runs the cross product of scenarios, ``--set`` grids, perturbed worlds,
engines, planners, cost models and seeds, ranks every run at every μ without
rerunning physics, and summarises how often each plan wins::

    from physplan.study import Study, run_study
    outcome = run_study(Study(scenarios=("two-rooms",), seeds=(1, 2, 3), mu=(0.0, 0.5, 1.0)), "s")
    outcome.summary["configurations"][0]["by_mu"]

Results go to a folder: ``runs.jsonl`` (one record per run, appended as it
finishes; a rerun resumes), ``summary.json`` and the plots. The command line
is ``physplan study`` (docs: the studies page).
"""

from __future__ import annotations

from physplan.study.config import Study, StudyError, read_study_file, study_from
from physplan.study.journal import RUNS_FILE, Journal, read_records, reproducible_record
from physplan.study.overrides import load_with_overrides, perturbations
from physplan.study.plan import RunConfiguration, StudyPlan, StudyTask, plan_study, run_task
from physplan.study.runner import SUMMARY_FILE, StudyOutcome, StudyProgress, run_study
from physplan.study.summary import quartiles, summarise, wilson_interval

__all__ = [
    "RUNS_FILE",
    "SUMMARY_FILE",
    "Journal",
    "RunConfiguration",
    "Study",
    "StudyError",
    "StudyOutcome",
    "StudyPlan",
    "StudyProgress",
    "StudyTask",
    "load_with_overrides",
    "perturbations",
    "plan_study",
    "quartiles",
    "read_records",
    "read_study_file",
    "reproducible_record",
    "run_study",
    "run_task",
    "study_from",
    "summarise",
    "wilson_interval",
]
