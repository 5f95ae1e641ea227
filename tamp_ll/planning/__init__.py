"""Skeleton generation and SeSamE refinement."""

from tamp_ll.planning.sesame import (
    PlannerConfig,
    PlannerConfigError,
    PlanResult,
    SampleAttempt,
    SeSamEPlanner,
    Timings,
)
from tamp_ll.planning.skeletons import SkeletonCache, SkeletonGenerator

__all__ = [
    "PlanResult",
    "PlannerConfig",
    "PlannerConfigError",
    "SampleAttempt",
    "SeSamEPlanner",
    "SkeletonCache",
    "SkeletonGenerator",
    "Timings",
]
