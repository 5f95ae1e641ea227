"""household_suite: the ten household families as one domain with shared controllers."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import Task
from tamp_ll.domains.household.features import FeatureSpec
from tamp_ll.domains.household.world import HouseholdDomain
from tamp_ll.domains.registry import HOUSEHOLD_FAMILIES

MIXED = "mixed"  # `active` value: a uniformly random member per problem


# The ten BEHAVIOR-style families, in the paper's order (conf/household_family/<name>.yaml).
FAMILIES = HOUSEHOLD_FAMILIES


class HouseholdSuite(HouseholdDomain):
    """All families at once; the rules are shared, so only problem generation dispatches."""

    name = "household_suite"

    def __init__(
        self,
        members: Mapping[str, HouseholdDomain],
        active: str,
        settle_steps: int,
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        """`members` must use the suite's feature set (each reads the run's `features`)."""
        super().__init__(settle_steps, features)
        if not members:
            raise ValueError("household_suite needs at least one member family")
        mixed = sorted(n for n, m in members.items() if m.feature_group != self.feature_group)
        if mixed:
            raise ValueError(
                f"suite members {', '.join(mixed)} use other features than "
                f"features={self.feature_group}"
            )
        self.members: dict[str, HouseholdDomain] = {}
        for name, member in members.items():
            if name != member.name:
                raise ValueError(f"suite member '{name}' is a '{member.name}' family")
            self.members[name] = member
        if active != MIXED and active not in self.members:
            raise ValueError(
                f"unknown suite member '{active}' (choose from: {', '.join(self.member_names)}"
                f", {MIXED})"
            )
        self.active = active

    @property
    def member_names(self) -> list[str]:
        """Member family names in configuration order."""
        return list(self.members)

    def domain_order(self, seed: int) -> list[str]:
        """A seeded permutation of the member names (the lifelong stream's family order)."""
        order = np.random.default_rng(seed).permutation(len(self.members))
        names = self.member_names
        return [names[i] for i in order]

    def sample_task(self, rng: np.random.Generator) -> Task:
        """A problem of the active member (or of a uniformly random one when `mixed`)."""
        if self.active == MIXED:
            name = self.member_names[int(rng.integers(len(self.members)))]
        else:
            name = self.active
        return self.sample_task_from(name, rng)

    def sample_task_from(self, name: str, rng: np.random.Generator) -> Task:
        """A problem of the named member; `Task.domain` is the member's name."""
        if name not in self.members:
            raise KeyError(f"unknown suite member '{name}'")
        return self.members[name].sample_task(rng)
