"""physplan plugin 'pddl' (bundled). It registers no component yet."""
