"""A report drawn: the HTML page and notebook displays, the plots of the world and the trajectories, animations."""
