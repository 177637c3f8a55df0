"""The robot skills' chart files (YAML) and the simulated robot's profile; see ``skills.library``."""
