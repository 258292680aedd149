"""physplan plugin 'pymunk' (bundled). It registers no component yet."""
