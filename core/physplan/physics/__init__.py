"""Physics: plans played out action by action (the prefix tree), where the work runs (executors), and the checks
every propagator shares (the integration limits of a world are a model's: :mod:`physplan.models.limits`)."""
