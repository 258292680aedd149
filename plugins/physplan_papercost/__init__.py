"""physplan plugin 'papercost' (bundled). It registers no component yet."""
