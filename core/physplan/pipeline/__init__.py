"""The jobs a user runs: scenario → plans → physics → costs → report (``physplan.run``), one plan by id
(``physplan execute``), provenance, and runs as OMPL benchmark logs (``physplan bench``)."""
