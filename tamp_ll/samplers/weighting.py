"""How the mixture weighs its components per call (config group `sampler/weighting`).

A weighting is one class here plus one `conf/sampler/weighting/<name>.yaml`. It sees the
candidate of every trained learned component at this call and returns a weight per
component, the base sampler included; the mixture draws one component by weight.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from tamp_ll.core.interfaces import Domain
from tamp_ll.core.structs import GroundOperator, State

MIXTURE_EPS = 1e-6  # weights are 1 / (err + eps)


@dataclass(frozen=True)
class Candidate:
    """One learned component's proposal at a call, with what its aux head predicts for it."""

    params: np.ndarray
    predicted_aux: np.ndarray


@dataclass(frozen=True)
class MixtureCall:
    """Everything a weighting may look at for one sampler call."""

    domain: Domain
    state: State
    ground_op: GroundOperator
    x: np.ndarray
    candidates: Mapping[str, Candidate]  # component name -> its proposal
    base_source: str  # the base component's name (uniform or handcrafted)
    aux_norm: np.ndarray | None  # n_d of the controller (geometric weighting)


def aux_error(predicted: np.ndarray, observed: np.ndarray, norm: np.ndarray) -> float:
    """sqrt(sum_d ((f_d - z_d) / n_d)^2): a component's normalized aux prediction error."""
    return float(np.sqrt(np.sum(((np.asarray(predicted) - np.asarray(observed)) / norm) ** 2)))


def uniform_error(aux_dim: int) -> float:
    """The base component's fixed error: sqrt(D), a random guess's normalized error."""
    return math.sqrt(aux_dim)


def inverse_error_weights(errors: Mapping[str, float]) -> dict[str, float]:
    """Normalized reliability weights proportional to 1 / (err + 1e-6)."""
    inverse = {name: 1.0 / (err + MIXTURE_EPS) for name, err in errors.items()}
    total = sum(inverse.values())
    return {name: value / total for name, value in inverse.items()}


class Weighting(ABC):
    """Per-call component weights of the mixture."""

    aux = "geometric"  # the aux target its models are trained to predict

    @abstractmethod
    def weights(self, call: MixtureCall) -> dict[str, float]:
        """Weights per component (the base first), summing to 1."""

    def describe(self) -> str:
        """Name for logs."""
        return type(self).__name__


class GeometricWeighting(Weighting):
    """The paper's rule: inverse normalized aux error; the base component's error is sqrt(D)."""

    def weights(self, call: MixtureCall) -> dict[str, float]:
        """1 / (err + eps) over the base and each candidate."""
        if call.aux_norm is None:
            raise ValueError("geometric weighting needs the aux normalization n_d")
        errors = {call.base_source: uniform_error(len(call.aux_norm))}
        for name, candidate in call.candidates.items():
            observed = call.domain.aux_signals(call.state, call.ground_op, candidate.params)
            errors[name] = aux_error(candidate.predicted_aux, observed, call.aux_norm)
        return inverse_error_weights(errors)


class UniformWeighting(Weighting):
    """Ablation: every available component weighs the same (1/3 each with two learned)."""

    def weights(self, call: MixtureCall) -> dict[str, float]:
        """Equal weights."""
        names = [call.base_source, *call.candidates]
        return dict.fromkeys(names, 1.0 / len(names))
