"""Samplers: the interface and the uniform sampler (re-exported here); the hand-crafted,
learned (specialized, generic, NSRT) and mixture samplers live in their modules."""

from tamp_ll.core.interfaces import Sampler
from tamp_ll.samplers.uniform import UniformSampler

__all__ = ["Sampler", "UniformSampler"]
