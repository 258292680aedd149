"""Knowledge: how a scenario name, a file or a PDDL pair becomes a :class:`~physplan.Scenario`, what-if overrides,
and the task level written back as PDDL."""
