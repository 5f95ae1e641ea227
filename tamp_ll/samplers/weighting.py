"""How the mixture weighs its components per call (config group `sampler/weighting`).

A weighting is one class here plus one `conf/sampler/weighting/<name>.yaml`. It sees the
candidate of every trained learned component at this call and returns a weight per
component, the base sampler included; the mixture draws one component by weight.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tamp_ll.core.interfaces import Domain
from tamp_ll.core.structs import GroundOperator, State

MIXTURE_EPS = 1e-6  # weights are 1 / (err + eps)


@dataclass
class ReferenceData:
    """What a reference run's mixture did, per controller key.

    `executed`: how many steps of the solved plans each component produced; `valid_x` /
    `valid_source`: the features and the component of every valid sample.
    """

    executed: dict[str, dict[str, int]] = field(default_factory=dict)
    valid_x: dict[str, list[np.ndarray]] = field(default_factory=dict)
    valid_source: dict[str, list[str]] = field(default_factory=dict)

    def add(self, controller: str, source: str, x: np.ndarray, valid: bool, in_plan: bool) -> None:
        """One sampler call of the reference run."""
        if in_plan:
            counts = self.executed.setdefault(controller, {})
            counts[source] = counts.get(source, 0) + 1
        if valid:
            self.valid_x.setdefault(controller, []).append(np.asarray(x, dtype=float))
            self.valid_source.setdefault(controller, []).append(source)


@dataclass(frozen=True)
class Candidate:
    """One learned component's proposal at a call, with what its aux head predicts for it."""

    params: np.ndarray
    predicted_aux: np.ndarray
    error: float | None = None  # its aux error, when scored in the batch it came from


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
    needs_norm = True  # reads an aux normalization from the bank ...
    norm_suffix = ""  # ... this one: `<controller key><suffix>`
    needs_reference = False  # fitted on an earlier run on the same problems (offline study)
    reference: str | None = None  # that run's eval_samplers entry (None: `<sampler>@uniform`)
    learns_from_outcomes = False  # reads the planner's outcomes (samplers/competence.py)

    def fit_reference(self, data: ReferenceData) -> None:  # noqa: B027 - optional hook
        """Fit on what an earlier run with another weighting did (proportional, classifier)."""

    def state(self) -> dict[str, Any]:
        """What `fit_reference` learned, picklable (sent to planning workers)."""
        return {}

    def batch_errors(
        self,
        domain: Domain,
        state: State,
        ground_op: GroundOperator,
        params: np.ndarray,
        predicted: np.ndarray,
        norm: np.ndarray | None,
    ) -> np.ndarray | None:
        """Every candidate's error of a fresh batch at once, or None (scored per call)."""
        return None

    def load_state(self, state: dict[str, Any]) -> None:  # noqa: B027 - optional hook
        """Restore `state()`."""

    @abstractmethod
    def weights(self, call: MixtureCall) -> dict[str, float]:
        """Weights per component (the base first), summing to 1."""

    def describe(self) -> str:
        """Name for logs."""
        return type(self).__name__


class GeometricWeighting(Weighting):
    """The paper's rule: inverse normalized aux error; the base component's error is sqrt(D).

    `candidates_per_component` > 1 is the authors' unreported option: each learned component
    proposes that many candidates per call and the one with the lowest aux error stands for
    it (its error is the component's); 1 is the paper's mixture. Scoring tests nothing
    against the world, so the call costs what the one returned candidate costs (samplers/
    base.py, "What counts as a sample"): the unused ones are never tested.
    """

    def __init__(self, candidates_per_component: int = 1) -> None:
        if not isinstance(candidates_per_component, int) or candidates_per_component < 1:
            raise ValueError(
                "sampler.weighting.candidates_per_component must be a positive integer, "
                f"got {candidates_per_component!r}"
            )
        self.candidates_per_component = candidates_per_component

    def batch_errors(
        self,
        domain: Domain,
        state: State,
        ground_op: GroundOperator,
        params: np.ndarray,
        predicted: np.ndarray,
        norm: np.ndarray | None,
    ) -> np.ndarray | None:
        """`aux_error` of a whole batch, from the domain's vectorized aux signals."""
        if norm is None:
            return None
        observed = domain.aux_signals_batch(state, ground_op, params)
        return np.sqrt(np.sum(((np.asarray(predicted) - observed) / norm) ** 2, axis=1))

    def weights(self, call: MixtureCall) -> dict[str, float]:
        """1 / (err + eps) over the base and each candidate."""
        if call.aux_norm is None:
            raise ValueError("geometric weighting needs the aux normalization n_d")
        errors = {call.base_source: uniform_error(len(call.aux_norm))}
        for name, candidate in call.candidates.items():
            if candidate.error is not None:
                errors[name] = candidate.error
                continue
            observed = call.domain.aux_signals(call.state, call.ground_op, candidate.params)
            errors[name] = aux_error(candidate.predicted_aux, observed, call.aux_norm)
        return inverse_error_weights(errors)


class UniformWeighting(Weighting):
    """Ablation: every available component weighs the same (1/3 each with two learned)."""

    needs_norm = False

    def weights(self, call: MixtureCall) -> dict[str, float]:
        """Equal weights."""
        names = [call.base_source, *call.candidates]
        return dict.fromkeys(names, 1.0 / len(names))


class DistanceWeighting(Weighting):
    """Ablation: the aux head learns one label, the distance of the intended point to the
    object (docs/architecture.md); error |f - d| / n with n the mean |d_i - d_j|."""

    aux = "distance"
    norm_suffix = "#distance"

    def weights(self, call: MixtureCall) -> dict[str, float]:
        """1 / (err + eps); the base component's error is 1 (sqrt of one dimension)."""
        if call.aux_norm is None:
            raise ValueError("distance weighting needs the distance normalization")
        distance_of = getattr(call.domain, "aux_distance", None)
        if distance_of is None:
            raise ValueError(f"domain {call.domain.name} has no aux_distance label")
        errors = {call.base_source: uniform_error(1)}
        for name, candidate in call.candidates.items():
            observed = np.array([distance_of(call.state, call.ground_op, candidate.params)])
            errors[name] = aux_error(candidate.predicted_aux, observed, call.aux_norm)
        return inverse_error_weights(errors)


class ReconstructionWeighting(Weighting):
    """Ablation: the aux head reconstructs x from (x, phi); error ||x - x_hat|| / n with n
    the mean ||x_i - x_j|| (a random guess scores about 1, like the base component)."""

    aux = "reconstruction"
    norm_suffix = "#reconstruction"

    def weights(self, call: MixtureCall) -> dict[str, float]:
        """1 / (err + eps) with the base component's error at 1."""
        if call.aux_norm is None:
            raise ValueError("reconstruction weighting needs the feature normalization")
        errors = {call.base_source: 1.0}
        for name, candidate in call.candidates.items():
            gap = float(np.linalg.norm(np.asarray(candidate.predicted_aux) - call.x))
            errors[name] = gap / float(call.aux_norm[0])
        return inverse_error_weights(errors)


class ProportionalWeighting(Weighting):
    """Ablation: fixed component frequencies per controller, those of the executed plan steps
    of a reference run (the `uniform` weighting on the same problems)."""

    needs_reference = True
    needs_norm = False

    def __init__(self, reference: str | None = None) -> None:
        self.reference = reference  # None: the same sampler with the uniform weighting
        self.frequencies: dict[str, dict[str, float]] = {}

    def fit_reference(self, data: ReferenceData) -> None:
        """Frequencies of each component among the reference's executed steps."""
        self.frequencies = {
            key: {source: n / sum(counts.values()) for source, n in counts.items()}
            for key, counts in data.executed.items()
        }

    def state(self) -> dict[str, Any]:
        """The frequencies."""
        return {"frequencies": self.frequencies}

    def load_state(self, state: dict[str, Any]) -> None:
        """Restore the frequencies."""
        self.frequencies = dict(state["frequencies"])

    def weights(self, call: MixtureCall) -> dict[str, float]:
        """The reference's frequencies over the components available at this call."""
        from tamp_ll.core.keys import generic_key

        frequencies = self.frequencies.get(generic_key(call.domain, call.ground_op))
        if frequencies is None:
            raise ValueError(
                f"proportional weighting was not fitted on {self.reference} for "
                f"{generic_key(call.domain, call.ground_op)}"
            )
        names = [call.base_source, *call.candidates]
        raw = {n: frequencies.get(n, 0.0) for n in names}
        total = sum(raw.values())
        if total <= 0:
            return dict.fromkeys(names, 1.0 / len(names))
        return {n: v / total for n, v in raw.items()}


class ClassifierWeighting(Weighting):
    """Ablation: an MLP (256-256, dropout 0.5) per controller predicts, from x, which component
    produced the reference run's valid samples; its probabilities are the weights."""

    needs_reference = True
    needs_norm = False

    def __init__(
        self,
        reference: str | None = None,
        hidden_dim: int = 256,
        dropout: float = 0.5,
        epochs: int = 100,
        batch_size: int = 32,
        learning_rate: float = 1e-3,
        seed: int = 0,
    ) -> None:
        self.reference = reference
        self.settings = {
            "hidden_dim": hidden_dim,
            "dropout": dropout,
            "epochs": epochs,
            "batch_size": batch_size,
            "learning_rate": learning_rate,
            "seed": seed,
        }
        self.models: dict[str, Any] = {}

    def fit_reference(self, data: ReferenceData) -> None:
        """One classifier per controller key on (x, component) of the valid samples."""
        from tamp_ll.models.component_classifier import fit_component_classifier

        self.models = {
            key: fit_component_classifier(
                np.stack(data.valid_x[key]), data.valid_source[key], **self.settings
            )
            for key in sorted(data.valid_x)
        }

    def state(self) -> dict[str, Any]:
        """The classifiers' weights and scalers."""
        return {"models": {k: m.state() for k, m in self.models.items()}}

    def load_state(self, state: dict[str, Any]) -> None:
        """Rebuild the classifiers."""
        from tamp_ll.models.component_classifier import ComponentClassifier

        self.models = {k: ComponentClassifier.from_state(v) for k, v in state["models"].items()}

    def weights(self, call: MixtureCall) -> dict[str, float]:
        """The classifier's probabilities over the components available at this call."""
        from tamp_ll.core.keys import generic_key

        key = generic_key(call.domain, call.ground_op)
        model = self.models.get(key)
        if model is None:
            raise ValueError(f"classifier weighting was not fitted on {self.reference} for {key}")
        probabilities = model.probabilities(call.x)
        names = [call.base_source, *call.candidates]
        raw = {n: probabilities.get(n, 0.0) for n in names}
        total = sum(raw.values())
        if total <= 0:
            return dict.fromkeys(names, 1.0 / len(names))
        return {n: v / total for n, v in raw.items()}
