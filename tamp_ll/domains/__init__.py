"""Domains: planar pymunk worlds (and later household pybullet scenes)."""
