"""Kinds of action at work: a ground action's kind and roles resolved from its schema, the motion request that
plays it out, and which installed components can play out and price the kinds a scenario uses."""
