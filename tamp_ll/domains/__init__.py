"""Domains: the planar pymunk worlds (planar/) and the household pybullet scenes (household/),
their names (registry.py) and the scene features' nearest-objects block (neighbors.py)."""
