"""Plugin discovery, isolation of broken plugins, allow/block lists, lookup errors."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import physplan
import pytest
from physplan import ComponentNotFound, PluginLoadError, hookimpl
from physplan.plugin.manager import PluginManager, use_plugin_manager

BUNDLED = {"owl", "pddl", "graphplan", "ompl", "pymunk", "pybullet", "papercost", "local", "dask"}


def make_distribution(root: Path, dist: str, modules: dict[str, str], entry_points: dict[str, str]) -> Path:
    """Lay out an installed distribution (a .dist-info with entry points) under ``root``.

    importlib.metadata finds it once ``root`` is on sys.path: real discovery, no mock.
    """
    root.mkdir(parents=True, exist_ok=True)
    for name, source in modules.items():
        (root / f"{name}.py").write_text(textwrap.dedent(source))
    info = root / f"{dist.replace('-', '_')}-1.2.3.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 1.2.3\n")
    lines = ["[physplan]"] + [f"{name} = {target}" for name, target in entry_points.items()]
    (info / "entry_points.txt").write_text("\n".join(lines) + "\n")
    return root


GOOD = """
    from physplan import CostComponent, CostSchema, hookimpl

    class Shout:
        schema = CostSchema(components=(CostComponent(name="noise", unit="dB"),))
        def action_cost(self, outcome):
            return {"noise": 1.0}
        def rank(self, evaluations):
            raise NotImplementedError

    @hookimpl
    def physplan_register_cost_models(registry):
        registry.add("shout", Shout, description="test cost")
"""


@pytest.fixture
def third_party(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A distribution 'physplan-thirdparty' with a good, a broken and two ill-formed plugins."""
    root = make_distribution(
        tmp_path / "site",
        "physplan-thirdparty",
        {
            "pp_good": GOOD,
            "pp_broken": "import definitely_not_installed_module\n",
            "pp_badsig": """
                from physplan import hookimpl
                @hookimpl
                def physplan_register_propagators(registry, unexpected):
                    pass
            """,
            "pp_typo": """
                from physplan import hookimpl
                @hookimpl
                def physplan_register_propagator(registry):
                    pass
            """,
            "pp_raises": """
                from physplan import hookimpl
                @hookimpl
                def physplan_register_motion_planners(registry):
                    raise RuntimeError("boom")
            """,
        },
        {"good": "pp_good", "broken": "pp_broken", "badsig": "pp_badsig", "typo": "pp_typo", "raises": "pp_raises"},
    )
    monkeypatch.syspath_prepend(str(root))
    monkeypatch.delenv("PHYSPLAN_PLUGINS", raising=False)
    monkeypatch.delenv("PHYSPLAN_DISABLE_PLUGINS", raising=False)
    return root


def test_importing_physplan_loads_no_plugin() -> None:
    code = "import sys, physplan; print(sorted(m for m in sys.modules if m.startswith('physplan_')))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_bundled_plugins_are_discovered_through_entry_points() -> None:
    manager = PluginManager()
    names = {info.name for info in manager.plugins()}
    assert names >= BUNDLED
    for info in manager.plugins():
        if info.name in BUNDLED:
            assert info.distribution == "physplan"
            assert info.version == physplan.__version__
            assert info.errors == []


def test_broken_plugins_are_reported_and_the_others_work(third_party: Path) -> None:
    manager = PluginManager()
    infos = {info.name: info for info in manager.plugins()}
    assert infos["good"].components == {"cost": ["shout"]}
    assert infos["good"].distribution == "physplan-thirdparty"
    assert infos["good"].version == "1.2.3"
    assert "ModuleNotFoundError" in infos["broken"].errors[0]
    assert "unexpected" in infos["badsig"].errors[0]
    assert "physplan_register_propagator" in infos["typo"].errors[0]
    assert "RuntimeError: boom" in infos["raises"].errors[0]
    messages = [str(e) for e in manager.errors]
    assert "physplan failed to load plugin 'broken' from dist physplan-thirdparty: ModuleNotFoundError" in " ".join(
        messages
    )
    component = manager.component("cost", "shout")
    assert component.plugin == "good"
    assert component.version == "1.2.3"
    assert component.create().action_cost(None) == {"noise": 1.0}
    assert set(infos) >= BUNDLED


def test_allow_list(third_party: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("PHYSPLAN_PLUGINS", "good")
    names = {info.name for info in PluginManager().plugins()}
    assert names == {"good"}


def test_empty_allow_list_loads_nothing(third_party: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("PHYSPLAN_PLUGINS", "")
    assert PluginManager().plugins() == []


def test_block_list(third_party: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("PHYSPLAN_DISABLE_PLUGINS", "broken, badsig,typo")
    infos = {info.name: info for info in PluginManager().plugins()}
    assert not {"broken", "badsig", "typo"} & set(infos)
    assert "good" in infos


def test_unknown_component_lists_installed_names(plugin_sandbox) -> None:
    sandbox = plugin_sandbox()

    class Plugin:
        @hookimpl
        def physplan_register_propagators(self, registry):
            registry.add("alpha", object)
            registry.add("beta", object)

    sandbox.register(Plugin(), "two-engines")
    with pytest.raises(ComponentNotFound, match=r"unknown propagator 'gamma'; installed: alpha, beta"):
        physplan.component("propagator", "gamma")
    assert set(physplan.components("propagator")) == {"alpha", "beta"}
    with pytest.raises(ValueError, match="unknown component kind"):
        physplan.components("engine")  # type: ignore[arg-type]


def test_a_name_two_third_party_plugins_register_belongs_to_neither(plugin_sandbox) -> None:
    sandbox = plugin_sandbox()

    class First:
        @hookimpl
        def physplan_register_cost_models(self, registry):
            registry.add("same", object)

    class Second(First):
        pass

    sandbox.register(First(), "first")
    sandbox.register(Second(), "second")
    assert physplan.components("cost") == {}
    with pytest.raises(physplan.PluginError, match="cost 'same' is registered by plugins 'first' and 'second'"):
        physplan.component("cost", "same")
    reasons = {e.plugin: e.reason for e in sandbox.manager.errors}
    assert reasons == dict.fromkeys(("first", "second"), "cost 'same' is registered by more than one plugin")


@pytest.mark.parametrize("name", ["aaadup", "zzzdup"])
def test_bundled_components_win_name_clashes_whatever_the_plugin_is_called(plugin_sandbox, name: str) -> None:
    from physplan_papercost import physplan_register_cost_models
    from physplan_pymunk import physplan_register_propagators

    sandbox = plugin_sandbox()

    class Impostor:
        @hookimpl
        def physplan_register_propagators(self, registry):
            registry.add("pymunk", object)

        @hookimpl
        def physplan_register_cost_models(self, registry):
            registry.add("paper", object)

    class Bundled:
        pass

    bundled = Bundled()
    bundled.physplan_register_propagators = physplan_register_propagators  # type: ignore[attr-defined]
    bundled.physplan_register_cost_models = physplan_register_cost_models  # type: ignore[attr-defined]
    sandbox.manager.register(Impostor(), name)
    sandbox.manager.register(bundled, "bundled", distribution="physplan", version=physplan.__version__)
    assert physplan.component("propagator", "pymunk").plugin == "bundled"
    assert physplan.component("cost", "paper").plugin == "bundled"
    infos = {info.name: info for info in sandbox.manager.plugins()}
    assert infos["bundled"].errors == []
    assert sorted(infos[name].errors) == [
        "cost 'paper' is physplan's own; this one is ignored",
        "propagator 'pymunk' is physplan's own; this one is ignored",
    ]


def test_unknown_capabilities_and_bad_names_are_the_plugins_error(plugin_sandbox) -> None:
    sandbox = plugin_sandbox()

    class Plugin:
        @hookimpl
        def physplan_register_propagators(self, registry):
            registry.add("fine", object, capabilities={"planar"})
            registry.add("loud", object, capabilities={"loud"})

        @hookimpl
        def physplan_register_cost_models(self, registry):
            registry.add("Shouty Name", object)

    sandbox.register(Plugin(), "odd")
    assert set(physplan.components("propagator")) == {"fine"}
    assert physplan.components("cost") == {}
    reasons = " | ".join(e.reason for e in sandbox.manager.errors)
    assert (
        "declares unknown capability 'loud'; a propagator may declare: 3d, articulated, attach, exact-state, "
        "freeze, grasp, planar, reference" in reasons
    )
    assert "invalid cost name 'Shouty Name'" in reasons


def test_create_checks_the_protocol(plugin_sandbox) -> None:
    sandbox = plugin_sandbox()

    class Half:
        def reset(self, world):
            pass

    class Plugin:
        @hookimpl
        def physplan_register_propagators(self, registry):
            registry.add("half", Half)

    sandbox.register(Plugin(), "half")
    with pytest.raises(
        physplan.PluginError,
        match=r"propagator 'half' \(plugin 'half'\) built a Half, which is not a Propagator; it lacks freeze, get_state, set_state, step",
    ):
        physplan.component("propagator", "half").create()


def test_hook_ordering_and_wrappers_go_through_pluggy(plugin_sandbox) -> None:
    sandbox = plugin_sandbox()
    calls: list[str] = []

    class Early:
        @hookimpl(tryfirst=True)
        def physplan_register_cost_models(self, registry):
            calls.append("early")
            registry.add("early", object)

    class Late:
        @hookimpl(trylast=True)
        def physplan_register_cost_models(self, registry):
            calls.append("late")
            registry.add("late", object)

    class Wrapper:
        @hookimpl(wrapper=True)
        def physplan_register_cost_models(self, registry):
            calls.append("before")
            result = yield
            calls.append(f"after: {', '.join(registry.names())}")
            registry.add("wrapped", object)
            return result

    sandbox.register(Late(), "a-late")
    sandbox.register(Early(), "z-early")
    sandbox.register(Wrapper(), "wrapper")
    assert set(physplan.components("cost")) == {"early", "late", "wrapped"}
    assert calls == ["before", "early", "late", "after: early, late"]
    assert physplan.component("cost", "wrapped").plugin == "wrapper"
    assert physplan.component("cost", "early").plugin == "z-early"


def test_directly_registered_bad_plugin_raises(plugin_sandbox) -> None:
    sandbox = plugin_sandbox()

    class Typo:
        @hookimpl
        def physplan_register_cost_model(self, registry):
            pass

    with pytest.raises(PluginLoadError, match="physplan_register_cost_model"):
        sandbox.register(Typo(), "typo")
    assert sandbox.manager.plugins() == []


def test_capabilities_are_checked(plugin_sandbox) -> None:
    sandbox = plugin_sandbox()

    class Plugin:
        @hookimpl
        def physplan_register_task_planners(self, registry):
            registry.add("tiny", object, capabilities={"typing"})

    sandbox.register(Plugin(), "tiny")
    component = physplan.component("planner", "tiny")
    component.require("typing")
    with pytest.raises(physplan.CapabilityError, match="does not support disjunctive-goals; it supports: typing"):
        component.require("disjunctive-goals")


def test_sandbox_restores_the_previous_manager(plugin_sandbox) -> None:
    before = physplan.get_plugin_manager()
    sandbox = plugin_sandbox()
    assert physplan.get_plugin_manager() is sandbox.manager
    with use_plugin_manager(PluginManager(entry_points=False)) as inner:
        assert physplan.get_plugin_manager() is inner
    assert physplan.get_plugin_manager() is sandbox.manager
    assert before is not sandbox.manager


def test_cli_plugins_json_from_another_directory(third_party: Path, tmp_path: Path) -> None:
    env = {**os.environ, "PYTHONPATH": str(third_party)}
    proc = subprocess.run(
        [sys.executable, "-m", "physplan", "plugins", "--json"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    infos = {info["name"]: info for info in json.loads(proc.stdout)}
    assert set(infos) >= BUNDLED
    assert infos["good"]["components"] == {"cost": ["shout"]}
    assert infos["broken"]["errors"]
    assert "Traceback" not in proc.stderr


PRINTS = """
    import os
    print("hello from a plugin")
    os.write(1, b"and from C\\n")  # below Python: the C library's stdout
""" + GOOD.replace('"shout"', '"whisper"')


@pytest.fixture
def hostile(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """Plugins that exit, interrupt, print or hang at import, beside a good one."""
    root = make_distribution(
        tmp_path / "hostile",
        "physplan-hostile",
        {
            "pp_good": GOOD,
            "pp_exits": "import sys\nsys.exit(3)\n",
            "pp_interrupts": "raise KeyboardInterrupt\n",
            "pp_prints": PRINTS,
            "pp_hangs": "import time\ntime.sleep(60)\n",
        },
        {
            "good": "pp_good",
            "exits": "pp_exits",
            "interrupts": "pp_interrupts",
            "prints": "pp_prints",
            "hangs": "pp_hangs",
        },
    )
    monkeypatch.syspath_prepend(str(root))
    monkeypatch.delenv("PHYSPLAN_PLUGINS", raising=False)
    monkeypatch.delenv("PHYSPLAN_DISABLE_PLUGINS", raising=False)
    return root


def test_exits_interrupts_output_and_hangs_at_import_are_contained(hostile: Path) -> None:
    env = {**os.environ, "PYTHONPATH": str(hostile), "PHYSPLAN_PLUGIN_TIMEOUT": "1"}
    proc = subprocess.run(
        [sys.executable, "-m", "physplan", "plugins", "--json"], capture_output=True, text=True, env=env, timeout=60
    )
    assert proc.returncode == 0, proc.stderr
    infos = {info["name"]: info for info in json.loads(proc.stdout)}  # stdout is clean JSON
    assert infos["good"]["components"] == {"cost": ["shout"]}
    assert infos["exits"]["errors"] == ["SystemExit: exit status 3"]
    assert infos["interrupts"]["errors"][0].startswith("KeyboardInterrupt")
    assert infos["hangs"]["errors"] == ["its import did not finish within 1 s (PHYSPLAN_PLUGIN_TIMEOUT)"]
    assert infos["prints"]["components"] == {"cost": ["whisper"]}
    assert infos["prints"]["warnings"] == ["printed at import (contained): 'hello from a plugin'"]
    assert proc.stderr == ""
    scenarios = subprocess.run(
        [sys.executable, "-m", "physplan", "scenarios", "--json"], capture_output=True, text=True, env=env, timeout=60
    )
    assert scenarios.returncode == 0, scenarios.stderr
    assert "two-rooms" in json.loads(scenarios.stdout)
