"""physplan plugin 'pybullet' (bundled). It registers no component yet."""
