"""``python -m physplan`` runs the CLI."""

from physplan.cli import main

main()
