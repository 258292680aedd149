"""physplan plugin 'owl' (bundled). It registers no component yet."""
