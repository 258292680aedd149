"""physplan plugin 'ompl' (bundled). It registers no component yet."""
