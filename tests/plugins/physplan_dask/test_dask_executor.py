"""The ``dask`` executor on real Dask clusters: the same study answer as ``local``, a killed worker's task rerun.

Clusters are small (one or two single-threaded worker processes) and the
study short (three seeds of two-rooms on pymunk); nothing is timed.
"""

from __future__ import annotations

import importlib.util
import json
import logging
import os
import signal
from pathlib import Path
from typing import Any

import physplan
import pytest
from physplan import Registry
from physplan.errors import NotAvailableError, PluginError
from physplan.study import (
    Study,
    StudyOutcome,
    StudyProgress,
    plan_study,
    read_records,
    reproducible_record,
    run_study,
)

distributed = pytest.importorskip("distributed")

from physplan_dask import physplan_register_executors  # noqa: E402
from physplan_dask.executor import DaskExecutor  # noqa: E402

STUDY = Study(scenarios=("two-rooms",), seeds=(1, 2, 3), mu=(0.0, 0.5, 1.0))


def _pure(path: Path) -> dict[str, Any]:
    """Key → record without what depends on where and how fast it ran."""
    records = {}
    for record in read_records(path / "runs.jsonl"):
        records[record["key"]] = reproducible_record(record)
    return records


@pytest.fixture(scope="module")
def local(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, StudyOutcome]:
    out = tmp_path_factory.mktemp("local") / "s"
    return out, run_study(STUDY, out, plots=False)


def test_dask_is_a_registered_executor_with_options() -> None:
    component = physplan.component("executor", "dask")
    assert component.supports("processes", "distributed")
    assert component.unavailable == ""
    assert {option.name for option in component.options()} == {"workers", "address", "timeout", "start_method"}
    with pytest.raises(PluginError, match="option workers: Input should be greater than or equal to 1"):
        component.create(workers=0)


def test_without_dask_the_executor_is_listed_unavailable_with_the_reason(monkeypatch: pytest.MonkeyPatch) -> None:
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "distributed" else real(name, *a))
    registry: Registry[Any] = Registry("executor")
    registry.bind("dask")
    physplan_register_executors(registry)
    component = registry.get("dask")
    assert component.unavailable == "needs distributed (pip install 'physplan[dask]')"
    with pytest.raises(NotAvailableError, match=r"is not available on this installation: needs distributed"):
        component.create(workers=2)


def test_local_with_one_or_two_workers_and_dask_give_the_same_runs_and_summary(
    local: tuple[Path, StudyOutcome], tmp_path: Path
) -> None:
    out, outcome = local
    expected = _pure(out)
    assert set(expected) == {task.key for task in plan_study(STUDY).tasks}
    for name, workers in (("local", 2), ("dask", 2)):
        other = tmp_path / name
        result = run_study(STUDY.model_copy(update={"executor": name, "workers": workers}), other, plots=False)
        assert _pure(other) == expected, name
        assert result.summary == outcome.summary, name
        assert json.loads((other / "summary.json").read_text(encoding="utf-8")) == json.loads(
            (out / "summary.json").read_text(encoding="utf-8")
        )
        assert {r["execution"]["executor"] for r in read_records(other / "runs.jsonl")} == {name}


def test_a_killed_dask_worker_s_task_is_rerun(local: tuple[Path, StudyOutcome], tmp_path: Path) -> None:
    executor = DaskExecutor(workers=2)
    killed: list[int] = []
    try:
        before = executor.worker_pids()
        assert len(before) == 2

        def kill_a_busy_worker(event: StudyProgress) -> None:
            if event.done != 1 or killed:
                return
            busy = [address for address, keys in executor._client.processing().items() if keys]
            assert busy, "a second task should be running while the first is recorded"
            pid = executor.worker_pids()[busy[0]]
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

        outcome = run_study(STUDY, tmp_path / "s", executor=executor, progress=kill_a_busy_worker, plots=False)
        assert killed
        assert outcome.ran == len(STUDY.seeds)
        assert _pure(tmp_path / "s") == _pure(local[0])
        after = executor.worker_pids()
        assert len(after) == 2  # the nanny replaced the killed worker
        assert killed[0] not in after.values()
    finally:
        executor.shutdown()


def test_an_existing_scheduler_by_address(local: tuple[Path, StudyOutcome], tmp_path: Path) -> None:
    # Dask's own default: spawned workers, which find physplan's plugins by entry point, as on another machine.
    cluster = distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.ERROR
    )
    try:
        study = Study(
            scenarios=("two-rooms",), seeds=(1,), mu=STUDY.mu, executor="dask", address=cluster.scheduler_address
        )
        run_study(study, tmp_path / "s", plots=False)
        (record,) = _pure(tmp_path / "s").values()
        assert record == _pure(local[0])[record["key"]]
    finally:
        cluster.close()


def test_an_unreachable_scheduler_is_one_line_and_writes_nothing(
    physplan_cli: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    result = physplan_cli(
        "study", "two-rooms", "--executor", "dask", "--address", "tcp://127.0.0.1:9", "-o", "executor.timeout=1",
        "--out", "s", "-q",
    )  # fmt: skip
    assert result.exit_code == 2, result.stderr
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith("physplan: error: executor 'dask': cannot reach the scheduler at tcp://127.0.0.1:9")
    assert list(tmp_path.iterdir()) == []
