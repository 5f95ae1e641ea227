"""Samplers: the interface, the uniform sampler and (later) learned ones."""

from tamp_ll.core.interfaces import Sampler
from tamp_ll.samplers.uniform import UniformSampler

__all__ = ["Sampler", "UniformSampler"]
