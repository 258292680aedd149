"""Physics: plans played out action by action (the prefix tree), where the work runs (executors), and the checks
and limits every propagator shares."""
