"""A fuzz of every command with hostile inputs in hostile environments, on a fixed budget.

Each case is one real ``physplan`` process, drawn by hypothesis with a fixed
seed (``derandomize``) and a fixed number of examples per command
(:data:`EXAMPLES`), never a wall-clock budget: the same cases run every time.
A case is a command with arguments drawn from hostile values — scenario files
with odd names (markup, ESC, a newline, an undecodable byte), mangled or
missing files, outputs that are links to a file outside the work folder,
dangling links, one path for two outputs, empty names, numbers at the edges
of every option — run with a hostile standard output (a closed pipe, a closed
descriptor, a full disk) and terminal encoding (ASCII, Latin-1, the C
locale).

A case fails on a traceback, exit status 3 (or any status but 0, 1, 2 and,
on a closed pipe, 141), a hang (the subprocess timeout is a hang detector
only, far above what any case takes), a file changed outside the work
folder, or a file written in it that no output option named.

Budget: 14 commands × :data:`EXAMPLES` (4) = 56 cases, about 0.9 s of CPU
each (mostly interpreter and plugin start-up; the runs are a few hundred
propagations), so about 50 s of CPU, 25–30 s on two cores.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import physplan
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not sys.platform.startswith("linux"), reason="closed descriptors and /dev/full"),
]

EXAMPLES = 4
"""Cases per command: the fixed budget (the seed is fixed too)."""

HANG = 180
"""Seconds after which a case counts as hung: a detector, far above the few seconds a case takes."""

TWO_ROOMS = physplan.bundled_scenarios()["two-rooms"].read_text(encoding="utf-8")
ODD_NAMES = [
    "world[draft].ttl",
    "a\nb.ttl",
    "\x1b]0;pwned\x07.ttl",
    "dir[/]b.ttl",
    "sp ace;x.ttl",
    "ünï α.ttl",
    os.fsdecode(b"\xff\xfe.ttl"),
    "-lead.ttl",
]
MANGLES = [
    ("pp:mass 5.0", "pp:mass 1e308"),
    ("pp:mass 5.0", "pp:mass -1"),
    ('rdfs:comment "', 'rdfs:comment "[/] \\u001b[2J [bold]'),
    ("pp:x ", "pp:x 1e400 ; pp:y "),
    (" .\n", " ;\n"),
]


@dataclass
class Case:
    """One process to run: its arguments, environment and the outputs it may write."""

    args: list[str] = field(default_factory=list)
    outputs: set[str] = field(default_factory=set)
    """Paths (relative to the work folder) the command may write: files, or folders it owns."""
    stdout: str = "pipe"
    env: dict[str, str] = field(default_factory=dict)


class Work:
    """A case's folders: ``work`` (the current folder) and ``outside`` (files that must not change)."""

    def __init__(self, root: Path, report: Path) -> None:
        self.root = root
        self.work = root / "work"
        self.outside = root / "outside"
        shutil.rmtree(root, ignore_errors=True)
        self.work.mkdir(parents=True)
        self.outside.mkdir()
        (self.outside / "victim.txt").write_text("a line the user wrote\n")
        self.report = report
        self.counter = 0

    def fresh(self, stem: str = "o") -> str:
        self.counter += 1
        return f"{stem}{self.counter}"


def _mostly(good: str, *bad: str) -> st.SearchStrategy[str]:
    """``good`` three times in four, else one of ``bad``: one hostile value at a time reaches deeper."""
    return st.sampled_from([good] * (3 * len(bad)) + list(bad))


def _scenario(draw: st.DrawFn, work: Work) -> str:
    kind = draw(st.sampled_from(["bundled", "bundled", "odd", "odd", "mangled", "missing", "folder", "pddl"]))
    if kind == "bundled":
        return "two-rooms"
    if kind == "missing":
        return "missing.ttl"
    if kind == "folder":
        (work.work / "folder.ttl").mkdir(exist_ok=True)
        return "folder.ttl"
    if kind == "pddl":
        (work.work / "d.pddl").write_text(
            "(define (domain d) (:predicates (p)) (:action a :parameters () :effect (p)))"
        )
        return "d.pddl"
    text = TWO_ROOMS
    name = draw(st.sampled_from(ODD_NAMES))
    if kind == "mangled":
        old, new = draw(st.sampled_from(MANGLES))
        text = text.replace(old, new, 1)
        name = f"m{work.fresh()}.ttl"
    (work.work / name).parent.mkdir(parents=True, exist_ok=True)  # "dir[/]b.ttl": a folder "dir[" and "]b.ttl"
    (work.work / name).write_text(text, encoding="utf-8")
    return name if not name.startswith("-") else f"./{name}"


def _output(draw: st.DrawFn, work: Work, case: Case, suffix: str) -> str:
    kind = draw(_mostly("plain", "link", "dangling", "same", "missing-folder", "empty", "odd"))
    if kind == "same" and case.outputs:
        return sorted(case.outputs)[0]
    name = work.fresh() + suffix
    if kind == "link":
        os.symlink(work.outside / "victim.txt", work.work / name)
    elif kind == "dangling":
        os.symlink(work.outside / "created-by-physplan", work.work / name)
    elif kind == "missing-folder":
        name = f"nowhere/{name}"
    elif kind == "empty":
        return ""
    elif kind == "odd":
        name = draw(st.sampled_from(ODD_NAMES)).replace(".ttl", suffix).replace("/", "")
        name = f"./{name}" if name.startswith("-") else name
    case.outputs.add(name)
    return name


INTS = _mostly("1", "0", "2", "-1", "x", "1e3", str(10**30), "99999999999999999999999")
SEEDS = _mostly("1", "1-2", "0", "1-0", "2-1", "1,1", "x", "1-3000000", "1-10000000000000000000000", "")


def _run(draw: st.DrawFn, work: Work, case: Case) -> None:
    case.args += ["run", _scenario(draw, work), "--budget", draw(_mostly("300", "1", "0", "x", str(10**15)))]
    case.args += ["--max-plans", draw(_mostly("1", "0", "x")), "-q"]
    for option, suffix in (("--json", ".json"), ("--plot", ".png"), ("--html", ".html"), ("--animate", ".gif")):
        if draw(st.booleans()):
            case.args += [option, _output(draw, work, case, suffix)]
    if draw(st.booleans()):
        case.args += ["-o", draw(st.sampled_from(["physics.substep=1e-12", "physics.substep=0", "motion.x=1", "=1"]))]
    if draw(st.booleans()):
        case.args += ["--set", draw(st.sampled_from(["box_c.mass=1e308", "box_c.mass=nan", "nobody.mass=1", "x"]))]


def _plans(draw: st.DrawFn, work: Work, case: Case) -> None:
    case.args += ["plans", _scenario(draw, work)]
    for flag in ("--json", "--count", "--shortest"):
        if draw(st.booleans()):
            case.args.append(flag)
    option = draw(st.sampled_from(["--horizon", "--extra-levels", "--max-plans", None]))
    if option is not None:
        case.args += [option, draw(INTS)]


def _graph(draw: st.DrawFn, work: Work, case: Case) -> None:
    scenario = _scenario(draw, work)
    case.args += ["graph", scenario, "--dot", "-" if draw(st.booleans()) else _output(draw, work, case, ".dot")]
    if draw(st.booleans()):
        case.args += ["--horizon", draw(INTS)]


def _validate(draw: st.DrawFn, work: Work, case: Case) -> None:
    case.args += ["validate", _scenario(draw, work)]
    if draw(st.booleans()):
        case.args += ["--set", draw(st.sampled_from(["box_c.mass=-1", "box_c.friction=1e300", "x=y"]))]


def _show(draw: st.DrawFn, work: Work, case: Case) -> None:
    case.args += ["show", _scenario(draw, work)] + (["--json"] if draw(st.booleans()) else [])


def _export(draw: st.DrawFn, work: Work, case: Case) -> None:
    kind = draw(_mostly("new", "existing", "links", "file", "proc"))
    folder = work.fresh("pddl")
    if kind == "existing":
        (work.work / folder).mkdir()
        (work.work / folder / "domain.pddl").write_text("old")
        case.outputs.add(f"{folder}/domain.pddl")
    elif kind == "links":
        (work.work / folder).mkdir()
        os.symlink(work.outside / "victim.txt", work.work / folder / "problem.pddl")
    elif kind == "file":
        (work.work / folder).write_text("a file, not a folder")
    elif kind == "proc":
        folder = "/proc/sys"
    case.outputs.add(folder)
    case.args += ["export-pddl", _scenario(draw, work), folder] + (["--force"] if draw(st.booleans()) else [])


def _scenarios(draw: st.DrawFn, work: Work, case: Case) -> None:
    case.args += ["scenarios"] + [flag for flag in ("--json", "--families") if draw(st.booleans())]


def _generate(draw: st.DrawFn, work: Work, case: Case) -> None:
    case.args += ["generate", draw(_mostly("corridors", "nope", ""))]
    case.args += ["--rooms", draw(_mostly("2", "1", "x", str(10**30))), "--corridors", draw(_mostly("2", "0", "1e3"))]
    if draw(st.booleans()):
        case.args += [draw(st.sampled_from(["--mixed", "--room", "--heavy", "--seed"])), draw(INTS)]
    case.args += ["--out", _output(draw, work, case, ".ttl")]


def _plugins(draw: st.DrawFn, work: Work, case: Case) -> None:
    case.args += ["plugins"] + [flag for flag in ("--json", "--options") if draw(st.booleans())]


def _show_report(draw: st.DrawFn, work: Work, case: Case) -> None:
    kind = draw(_mostly("good", "mangled", "mangled", "missing", "not-json"))
    path = work.work / "report.json"
    text = work.report.read_text(encoding="utf-8")
    if kind == "mangled":
        old = draw(st.sampled_from(['"seed": 1', '"best": ', '"x_max": ', '"id": 2', '"plans": [']))
        new = draw(st.sampled_from(['"seed": 1e400', '"seed": NaN', '"id": 1', '"plans": [[[[', '"x": ']))
        text = text.replace(old, new, 1)
    if kind != "missing":
        path.write_text(text if kind != "not-json" else "{not json", encoding="utf-8")
    case.args += ["show-report", "report.json"]
    for option, suffix in (("--plot", ".png"), ("--html", ".html")):
        if draw(st.booleans()):
            case.args += [option, _output(draw, work, case, suffix)]


def _study(draw: st.DrawFn, work: Work, case: Case) -> None:
    out = draw(_mostly("s", "", "link", "file"))
    if out == "link":
        (work.work / "s2").mkdir()
        os.symlink(work.outside / "victim.txt", work.work / "s2" / "runs.jsonl")
        out = "s2"
    elif out == "file":
        (work.work / "f").write_text("not a folder")
        out = "f"
    case.outputs.add(out or "s")
    case.args += ["study", _scenario(draw, work), "--out", out, "--seeds", draw(SEEDS), "--budget", "300"]
    case.args += ["--max-plans", "1", "-q", "--no-plots"]
    if draw(st.booleans()):
        case.args += [
            draw(st.sampled_from(["--mu", "--physics", "--executor"])),
            draw(st.sampled_from(["", "x", "2", "0.5"])),
        ]


def _execute(draw: st.DrawFn, work: Work, case: Case) -> None:
    case.args += ["execute", _scenario(draw, work), "--plan", draw(INTS), "--budget", "300"]
    if draw(st.booleans()):
        case.args.append("--json")


def _sim(draw: st.DrawFn, work: Work, case: Case) -> None:
    case.args += [
        "sim",
        _scenario(draw, work),
        "--force",
        draw(_mostly("10,0", "1e308,0", "nan,0", "x", "1,2,3")),
    ]
    case.args += ["--seconds", draw(_mostly("1", "0", "-1", "3600", "1e300", "nan"))]
    if draw(st.booleans()):
        case.args += ["--substep", draw(_mostly("0.01", "1e-300", "1e-6", "0", "2"))]
    if draw(st.booleans()):
        case.args.append("--json")


def _bench(draw: st.DrawFn, work: Work, case: Case) -> None:
    case.args += ["bench", _scenario(draw, work), "--seeds", draw(SEEDS), "--budget", "300"]
    case.args += ["--out", _output(draw, work, case, ".log")]
    if draw(st.booleans()):
        case.args += ["--db", _output(draw, work, case, ".db")]
    if draw(st.booleans()):
        case.args.append("--force")


COMMANDS = {
    "run": _run,
    "plans": _plans,
    "graph": _graph,
    "validate": _validate,
    "show": _show,
    "export-pddl": _export,
    "scenarios": _scenarios,
    "plugins": _plugins,
    "show-report": _show_report,
    "study": _study,
    "execute": _execute,
    "sim": _sim,
    "bench": _bench,
    "generate": _generate,
}
ENCODINGS: list[dict[str, str]] = [
    {},
    {"PYTHONIOENCODING": "ascii"},
    {"PYTHONIOENCODING": "latin-1"},
    {"LC_ALL": "C", "PYTHONUTF8": "0"},
]


def _snapshot(folder: Path) -> dict[str, tuple[str, bytes]]:
    """Every entry under ``folder``: its kind and its content (a link's target, a file's digest)."""
    found: dict[str, tuple[str, bytes]] = {}
    for path in sorted(folder.rglob("*")):
        name = str(path.relative_to(folder))
        if path.is_symlink():
            found[name] = ("link", os.fsencode(os.readlink(path)))
        elif path.is_file():
            found[name] = ("file", hashlib.sha256(path.read_bytes()).digest())
        else:
            found[name] = ("dir", b"")
    return found


def _allowed(name: str, outputs: set[str]) -> bool:
    for output in outputs:
        clean = os.path.normpath(output) if output else output
        if name == clean or name.startswith(clean.rstrip("/") + "/"):
            return True
    return False


def _execute_case(case: Case, work: Work) -> subprocess.CompletedProcess[bytes]:
    env = {**os.environ, **case.env}
    stdout: Any = subprocess.PIPE
    closer = None
    preexec = None
    if case.stdout == "full":
        stdout = closer = open("/dev/full", "wb")  # noqa: SIM115  (closed below)
    elif case.stdout == "closed-pipe":
        read, write = os.pipe()
        os.close(read)
        stdout = write
    elif case.stdout == "closed":

        def preexec() -> None:
            os.close(1)

        stdout = subprocess.DEVNULL
    try:
        return subprocess.run(
            [sys.executable, "-m", "physplan", *case.args],
            stdout=stdout,
            stderr=subprocess.PIPE,
            cwd=work.work,
            env=env,
            timeout=HANG,
            preexec_fn=preexec,
            check=False,
        )
    finally:
        if closer is not None:
            closer.close()
        if isinstance(stdout, int) and stdout >= 0 and case.stdout == "closed-pipe":
            os.close(stdout)


@pytest.fixture(scope="module")
def report_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("report") / "report.json"
    path.write_text(physplan.run("two-rooms", budget=3000, max_plans=2).to_json(), encoding="utf-8")
    return path


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_command_survives_hostile_inputs_and_environments(
    command: str, tmp_path: Path, report_file: Path
) -> None:
    @settings(
        max_examples=EXAMPLES,
        derandomize=True,
        database=None,
        deadline=None,
        suppress_health_check=list(HealthCheck),
    )
    @given(data=st.data())
    def case(data: st.DataObject) -> None:
        work = Work(tmp_path / "case", report_file)
        drawn = Case(
            stdout=data.draw(st.sampled_from(["pipe", "pipe", "closed-pipe", "closed", "full"]), label="stdout"),
            env=data.draw(st.sampled_from(ENCODINGS), label="encoding"),
        )
        COMMANDS[command](data.draw, work, drawn)
        outside, before = _snapshot(work.outside), _snapshot(work.work)
        try:
            done = _execute_case(drawn, work)
        except subprocess.TimeoutExpired:
            pytest.fail(f"hung for {HANG} s: physplan {drawn.args!r} (stdout {drawn.stdout}, env {drawn.env})")
        err = done.stderr.decode("utf-8", "replace")
        where = f"physplan {drawn.args!r} (stdout {drawn.stdout}, env {drawn.env}): exit {done.returncode}\n{err}"
        assert "Traceback" not in err, where
        assert "Exception ignored" not in err, where
        allowed = {0, 1, 2} | ({141} if drawn.stdout == "closed-pipe" else set())
        assert done.returncode in allowed, where
        assert _snapshot(work.outside) == outside, f"a file outside the work folder changed: {where}"
        after = _snapshot(work.work)
        changed = [name for name, entry in after.items() if before.get(name) != entry]
        stray = [name for name in changed if not _allowed(name, drawn.outputs)]
        assert not stray, f"written where no output option points: {stray}: {where}"
        gone = [name for name in before if name not in after and not _allowed(name, drawn.outputs)]
        assert not gone, f"removed: {gone}: {where}"

    case()
