"""MJCF models of the three mechanisms (installed as hapamp_sim.models)."""
