"""suite_2d: the five planar domains as one domain with shared controllers."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import Object, State, Task, Type
from tamp_ll.domains.planar.features import FeatureSpec
from tamp_ll.domains.planar.world import PlanarDomain

MIXED = "mixed"  # `active` value: a uniformly random member per problem


class PlanarSuite(PlanarDomain):
    """All member domains at once: union of types, rules dispatched by the owning member."""

    name = "suite_2d"

    def __init__(
        self,
        members: Mapping[str, PlanarDomain],
        active: str,
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        """`members` come from their calibrated configs (conf/domain/suite_2d.yaml); they
        must use the suite's feature set."""
        super().__init__(features=features)
        members = dict(members)
        if not members:
            raise ValueError("suite_2d needs at least one member domain")
        mixed = sorted(n for n, m in members.items() if m.feature_group != self.feature_group)
        if mixed:
            raise ValueError(
                f"suite members {', '.join(mixed)} use other features than "
                f"features={self.feature_group}"
            )
        self.members: dict[str, PlanarDomain] = {}
        self._owner: dict[str, PlanarDomain] = {}
        for name, member in members.items():
            if name != member.name:
                raise ValueError(f"suite member '{name}' is a '{member.name}' domain")
            self.members[name] = member
            for type_ in (*member.object_types, *member.container_types):
                if type_.name in self._owner:
                    raise ValueError(f"type '{type_.name}' belongs to two suite members")
                self._owner[type_.name] = member
        self.object_types = tuple(t for m in self.members.values() for t in m.object_types)
        self.container_types = tuple(t for m in self.members.values() for t in m.container_types)
        self.active = active
        if active != MIXED and active not in self.members:
            raise ValueError(
                f"unknown suite member '{active}' (choose from: {', '.join(self.member_names)}"
                f", {MIXED})"
            )

    @property
    def member_names(self) -> list[str]:
        """Member domain names in configuration order."""
        return list(self.members)

    def owner(self, type_: Type) -> PlanarDomain | None:
        """The member whose concrete types include `type_` (None for shared base types)."""
        return self._owner.get(type_.name)

    def domain_order(self, seed: int) -> list[str]:
        """A seeded permutation of the member names (the lifelong stream's domain order)."""
        order = np.random.default_rng(seed).permutation(len(self.members))
        names = self.member_names
        return [names[i] for i in order]

    # ----- problems -------------------------------------------------------------------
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

    # ----- rules, dispatched to the owning member -------------------------------------
    def contains(self, state: State, obj: Object, container: Object) -> bool:
        """The container's member decides In(obj, container)."""
        member = self.owner(container.type)
        if member is None:
            return super().contains(state, obj, container)
        return member.contains(state, obj, container)

    def pick_allowed(self, state: State, obj: Object, tip_local: np.ndarray, theta: float) -> bool:
        """The object's member decides whether a grasp is allowed."""
        member = self.owner(obj.type)
        if member is None:
            return super().pick_allowed(state, obj, tip_local, theta)
        return member.pick_allowed(state, obj, tip_local, theta)

    def nav_reference(self, state: State, obj: Object, target_local: np.ndarray) -> np.ndarray:
        """The object's member gives NavigateTo's reference point."""
        member = self.owner(obj.type)
        if member is None:
            return super().nav_reference(state, obj, target_local)
        return member.nav_reference(state, obj, target_local)

    def place_regions(
        self, state: State, container: Object
    ) -> list[tuple[np.ndarray, float, float]]:
        """The container's member gives its place regions."""
        member = self.owner(container.type)
        if member is None:
            return super().place_regions(state, container)
        return member.place_regions(state, container)

    def approach_zone(self, type_: Type, vec: np.ndarray) -> np.ndarray | None:
        """The type's member gives the zone its generator keeps free."""
        member = self.owner(type_)
        return None if member is None else member.approach_zone(type_, vec)

    def outline(self, state: State, obj: Object) -> np.ndarray:
        """The object's member gives its drawn outline."""
        member = self.owner(obj.type)
        return super().outline(state, obj) if member is None else member.outline(state, obj)

    def draw_extras(self, ax, state: State) -> None:  # matplotlib axes
        """Each member present in the state draws its own marks."""
        present = {self.owner(o.type) for o in state.objects} - {None}
        for member in self.members.values():
            if member in present:
                member.draw_extras(ax, state)
