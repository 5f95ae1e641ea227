"""Sampler-model keys: which learned model serves a ground operator.

A specialized key names the controller and the types of its objects (`Pick[book]`); a generic
key names the controller alone (`Pick`) and pools every type. Both carry the domain's
`sampler_namespace` (`household/Pick`), so unrelated domain families never share a model.
A domain node may carry `MODEL_SCOPE_KEY` (the lifelong stream's `model_scope=domain`): the
domain's name is then appended to its namespace (`books/Pick`), so no model is shared with
another domain of the family.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from tamp_ll.core.structs import Controller, GroundOperator

if TYPE_CHECKING:
    from tamp_ll.core.interfaces import Domain


# The key of a domain node that scopes its models to it (popped before instantiation).
MODEL_SCOPE_KEY = "model_scope"


def namespaced(namespace: str, key: str) -> str:
    """`namespace/key`, or `key` for the empty namespace."""
    return f"{namespace}/{key}" if namespace else key


def specialized_key(domain: Domain, ground_op: GroundOperator) -> str:
    """The typed-operator key, e.g. `Place[book,shelf]`."""
    return namespaced(domain.sampler_namespace, ground_op.key)


def controller_key(domain: Domain, controller: Controller) -> str:
    """The generic key of a controller, e.g. `Place` or `household/Grasp`."""
    return namespaced(domain.sampler_namespace, controller.name)


def generic_key(domain: Domain, ground_op: GroundOperator) -> str:
    """The controller key of a ground operator."""
    return controller_key(domain, ground_op.controller)


def family_namespace(domain: Domain) -> str:
    """The namespace of the domain's family: its own, less a model scope's suffix."""
    if domain.model_scope is None:
        return domain.sampler_namespace
    family, _, _ = domain.sampler_namespace.rpartition(domain.model_scope)
    return family.rstrip("/")
