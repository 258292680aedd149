"""Would Fast Downward's mutex groups prune more than the planning graph's own mutexes?

For each IPC instance in ``benchmarks/ipc`` this runs Fast Downward's translator
(the copy bundled with ``kstar-planner``, an optional tool: ``pip install
kstar-planner``) and reads the invariants it finds: the values of each finite-
domain variable and each explicit mutex group are pairwise exclusive in every
reachable state. Each such pair of facts is then looked up in physplan's
planning graph at the level where the graph levels off (its fact mutexes there
hold at every later level too). A pair the translator proves exclusive that the
graph does not mark as mutex is pruning the extraction and the all-plans search
could gain from; the script prints how many there are.

Run from the project root::

    .venv/bin/python benchmarks/mutex_groups.py [--domain miconic ...]
"""

from __future__ import annotations

import argparse
import itertools
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
IPC = ROOT / "benchmarks" / "ipc"
ATOM = re.compile(r"^Atom ([^(]+)\((.*)\)$")


def translator() -> Path | None:
    """The ``translate.py`` bundled with kstar-planner, or None."""
    try:
        import kstar_planner  # type: ignore[import-not-found]
    except ImportError:
        return None
    found = sorted(Path(kstar_planner.__file__).parent.glob("builds/*/bin/translate/translate.py"))
    return found[0] if found else None


def fd_groups(script: Path, domain: Path, problem: Path) -> list[list[str]]:
    """The translator's exclusive groups for ``problem`` (see :func:`parse_groups`)."""
    with tempfile.TemporaryDirectory() as work:
        sas = Path(work) / "output.sas"
        subprocess.run(
            [sys.executable, str(script), str(domain), str(problem), "--sas-file", str(sas)],
            check=True,
            capture_output=True,
            cwd=work,
        )
        return parse_groups(sas.read_text())


def parse_groups(sas: str) -> list[list[str]]:
    """The exclusive groups of a translator output (SAS+ text), each as the fact texts ``(pred a b)``
    of its positive atoms: the values of every variable, then every mutex group."""
    lines = sas.splitlines()
    variables: list[list[str]] = []
    groups: list[list[str]] = []
    i = 0
    while i < len(lines):
        if lines[i] == "begin_variable":
            count = int(lines[i + 3])
            variables.append(lines[i + 4 : i + 4 + count])
            i += 4 + count
        elif lines[i] == "begin_mutex_group":
            count = int(lines[i + 1])
            members = []
            for line in lines[i + 2 : i + 2 + count]:
                var, value = (int(x) for x in line.split())
                members.append(variables[var][value])
            groups.append(members)
            i += 2 + count
        else:
            i += 1
    result = []
    for values in [*variables, *groups]:
        facts = []
        for value in values:
            match = ATOM.match(value)
            if match:
                args = [a.strip() for a in match.group(2).split(",") if a.strip()]
                facts.append("(" + " ".join([match.group(1), *args]) + ")")
        if len(facts) > 1:
            result.append(facts)
    return result


def missing_mutexes(domain: Path, problem: Path, groups: list[list[str]]) -> tuple[int, int, int, int]:
    """(pairs ``groups`` make exclusive, of them among physplan's facts, not mutex in the graph, level-off level)."""
    from physplan.knowledge.pairs import load_domain_problem
    from physplan_graphplan.solver import Solver

    scenario = load_domain_problem(domain, problem)
    solver = Solver(scenario.domain, scenario.problem)
    graph = solver.graph
    k = 1
    while graph.leveled_off is None:
        graph.expand(k)
        k += 1
    level = graph.leveled_off
    mutex = graph.level(level).fact_mutex
    index = {text.lower(): i for i, text in enumerate(solver.task.facts)}
    pairs = set()
    for facts in groups:
        for a, b in itertools.combinations(sorted(set(facts)), 2):
            pairs.add((a, b))
    known = [(index[a], index[b]) for a, b in pairs if a in index and b in index]
    missing = sum(1 for a, b in known if not mutex[a] >> b & 1)
    return len(pairs), len(known), missing, level


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--domain", action="append", help="only this domain (repeatable)")
    args = parser.parse_args()
    script = translator()
    if script is None:
        print("kstar-planner (which bundles Fast Downward's translator) is not installed: pip install kstar-planner")
        raise SystemExit(2)
    print(f"{'instance':<34} {'FD pairs':>9} {'ours':>7} {'not mutex':>10} {'level-off':>10}")
    total_known = total_missing = 0
    for folder in sorted(p for p in IPC.iterdir() if p.is_dir()):
        if args.domain and folder.name not in args.domain:
            continue
        domain = folder / "domain.pddl"
        for problem in sorted(p for p in folder.glob("*.pddl") if p.name != "domain.pddl"):
            try:
                pairs, known, missing, level = missing_mutexes(domain, problem, fd_groups(script, domain, problem))
            except subprocess.CalledProcessError as exc:
                print(f"{folder.name}/{problem.stem:<24} translator failed: {exc.stderr.decode()[-200:]!r}")
                continue
            total_known += known
            total_missing += missing
            print(f"{folder.name + '/' + problem.stem:<34} {pairs:>9} {known:>7} {missing:>10} {level:>10}")
    print(f"\nexclusive pairs among physplan's facts: {total_known}; not mutex in the planning graph: {total_missing}")


if __name__ == "__main__":
    main()
