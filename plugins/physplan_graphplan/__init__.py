"""physplan plugin 'graphplan' (bundled). It registers no component yet."""
