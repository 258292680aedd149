"""physplan's kit for tests: opt-in pytest fixtures and conformance suites.

Enable it in a ``conftest.py``::

    pytest_plugins = ["physplan.testing"]
"""

from physplan.testing.fixtures import PluginSandbox, physplan_cli, plugin_sandbox

__all__ = ["PluginSandbox", "physplan_cli", "plugin_sandbox"]
