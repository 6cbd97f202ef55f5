"""Motions as paths in one parameter: trajectories, ``θ(x)``, reference torques, vector fields."""
