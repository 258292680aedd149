pytest_plugins = ["physplan.testing"]
