"""The sampler bank: specialized and generic diffusion models, NSRT baselines, the mixture.

Specialized keys are typed operators (`Pick[book]`); generic keys are controllers (`Pick`),
pooled over every type and domain seen so far. `BankSampler` is what the planner calls.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch

from tamp_ll.core.interfaces import Domain, Sampler
from tamp_ll.core.io import atomic_path
from tamp_ll.core.structs import Controller, GroundOperator, State
from tamp_ll.learning.dataset import TransitionDataset
from tamp_ll.learning.fitting import TrainerSettings, seeded_init
from tamp_ll.samplers.diffusion import DiffusionConfig, DiffusionSampler
from tamp_ll.samplers.nsrt import NSRTConfig, NSRTSampler

UNIFORM, SPECIALIZED, GENERIC, NSRT, MIXTURE = (
    "uniform",
    "specialized",
    "generic",
    "nsrt",
    "mixture",
)
MODES = (UNIFORM, SPECIALIZED, GENERIC, MIXTURE, NSRT)
MIXTURE_EPS = 1e-6  # weights are 1 / (err + eps)
UNKNOWN_TYPE_GENERIC_WEIGHT = 0.5  # untrained specialized model: 0.5 generic + 0.5 uniform
CHECKPOINT_FORMAT = "tamp_ll.sampler_bank"
CHECKPOINT_VERSION = 1


class CheckpointError(ValueError):
    """A bank checkpoint that is missing, corrupt or does not fit the domain."""


# ----- mixture weights -------------------------------------------------------------------
def aux_error(predicted: np.ndarray, observed: np.ndarray, norm: np.ndarray) -> float:
    """sqrt(sum_d ((f_d - z_d) / n_d)^2): a component's normalized aux prediction error."""
    return float(np.sqrt(np.sum(((np.asarray(predicted) - np.asarray(observed)) / norm) ** 2)))


def uniform_error(aux_dim: int) -> float:
    """The uniform component's fixed error: sqrt(D), a random guess's normalized error."""
    return math.sqrt(aux_dim)


def mixture_weights(errors: Mapping[str, float]) -> dict[str, float]:
    """Normalized reliability weights proportional to 1 / (err + 1e-6)."""
    inverse = {name: 1.0 / (err + MIXTURE_EPS) for name, err in errors.items()}
    total = sum(inverse.values())
    return {name: value / total for name, value in inverse.items()}


def _key_seed(seed: int, key: str) -> int:
    """A stable per-model seed (Python's hash() is salted per process)."""
    return (seed * 1_000_003 + zlib.crc32(key.encode())) % (2**31)


# ----- the bank ------------------------------------------------------------------------
class SamplerBank:
    """Every learned model, the data counts they were fitted on, and the aux normalization."""

    def __init__(
        self,
        model_config: Mapping[str, Any] | None = None,
        nsrt_config: Mapping[str, Any] | None = None,
        aux_norm: Mapping[str, Sequence[float]] | None = None,
        trainer: TrainerSettings | None = None,
        seed: int = 0,
        meta: Mapping[str, Any] | None = None,
    ) -> None:
        self.model_config = dict(model_config or {})
        self.nsrt_config = dict(nsrt_config or {})
        DiffusionConfig.from_dict(self.model_config)  # validate early
        NSRTConfig.from_dict(self.nsrt_config)
        self.aux_norm = {k: np.asarray(v, dtype=float) for k, v in (aux_norm or {}).items()}
        self.trainer = trainer
        self.seed = seed
        self.meta = dict(meta or {})
        self.specialized: dict[str, DiffusionSampler] = {}
        self.generic: dict[str, DiffusionSampler] = {}
        self.nsrt: dict[str, NSRTSampler] = {}
        self.boxes: dict[str, tuple[list[float], list[float]]] = {}
        self.data_counts: dict[str, int] = {}

    @property
    def config(self) -> DiffusionConfig:
        """The diffusion hyperparameters."""
        return DiffusionConfig.from_dict(self.model_config)

    def _new_diffusion(
        self, data: Mapping[str, np.ndarray], controller: Controller, seed: int
    ) -> DiffusionSampler:
        return seeded_init(
            seed,
            DiffusionSampler,
            x_dim=data["x"].shape[1],
            phi_dim=controller.dim,
            z_dim=data["z"].shape[1],
            param_low=list(controller.low),
            param_high=list(controller.high),
            config=self.model_config,
        )

    def fit(
        self,
        dataset: TransitionDataset,
        controllers: Mapping[str, Controller],
        kinds: Sequence[str] = (SPECIALIZED, GENERIC),
        epochs: int | None = None,
        min_records: int = 1,
    ) -> dict[str, int]:
        """Fit new models of the requested kinds on the dataset; returns records per model."""
        epochs = self.config.epochs if epochs is None else epochs
        fitted: dict[str, int] = {}
        for controller_name in dataset.controllers:
            controller = controllers[controller_name]
            self.boxes[controller_name] = (list(controller.low), list(controller.high))
            groups: list[tuple[str, str, Mapping[str, np.ndarray]]] = []
            if SPECIALIZED in kinds:
                groups += [
                    (SPECIALIZED, k, dataset.select(k)) for k in dataset.keys_of(controller_name)
                ]
            if GENERIC in kinds:
                groups.append((GENERIC, controller_name, dataset.select_generic(controller_name)))
            for kind, key, data in groups:
                if len(data["x"]) < min_records:
                    continue
                table = self.specialized if kind == SPECIALIZED else self.generic
                seed = _key_seed(self.seed, f"{kind}:{key}")
                model = self._new_diffusion(data, controller, seed)
                model.fit_data(data["x"], data["phi"], data["z"], epochs, seed, self.trainer)
                table[key] = model
                fitted[f"{kind}:{key}"] = self.data_counts[f"{kind}:{key}"] = len(data["x"])
            if NSRT in kinds:
                for key in dataset.keys_of(controller_name):
                    positives, negatives = dataset.select(key), dataset.select(key, "failed")
                    if len(positives["x"]) < min_records:
                        continue
                    seed = _key_seed(self.seed, f"nsrt:{key}")
                    model = seeded_init(
                        seed,
                        NSRTSampler,
                        positives["x"].shape[1],
                        controller.dim,
                        list(controller.low),
                        list(controller.high),
                        self.nsrt_config,
                    )
                    model.fit_data(
                        positives["x"],
                        positives["phi"],
                        negatives["x"],
                        negatives["phi"],
                        seed,
                        self.trainer,
                    )
                    self.nsrt[key] = model
                    fitted[f"nsrt:{key}"] = self.data_counts[f"nsrt:{key}"] = len(positives["x"])
        return fitted

    def check_compatible(self, domain: Domain) -> None:
        """Fail clearly if the domain's controllers differ from the ones the bank was fitted on."""
        for controller in domain.controllers:
            box = self.boxes.get(controller.name)
            if box is not None and (list(controller.low), list(controller.high)) != (
                list(box[0]),
                list(box[1]),
            ):
                raise CheckpointError(
                    f"bank was fitted with a different {controller.name} parameter box "
                    f"({box[0]}..{box[1]}) than domain {domain.name} uses "
                    f"({list(controller.low)}..{list(controller.high)})"
                )

    # ----- checkpoints ----------------------------------------------------------------
    def state(self) -> dict[str, Any]:
        """Everything needed to rebuild the bank, as plain Python and tensors."""

        def pack(model: DiffusionSampler | NSRTSampler) -> dict[str, Any]:
            init = dict(model.hparams) if isinstance(model, DiffusionSampler) else model.init_args
            return {"init": init, "state_dict": model.state_dict()}

        return {
            "format": CHECKPOINT_FORMAT,
            "version": CHECKPOINT_VERSION,
            "model_config": self.model_config,
            "nsrt_config": self.nsrt_config,
            "aux_norm": {k: v.tolist() for k, v in self.aux_norm.items()},
            "seed": self.seed,
            "meta": self.meta,
            "boxes": self.boxes,
            "data_counts": self.data_counts,
            "specialized": {k: pack(m) for k, m in self.specialized.items()},
            "generic": {k: pack(m) for k, m in self.generic.items()},
            "nsrt": {k: pack(m) for k, m in self.nsrt.items()},
        }

    def save(self, path: str | Path) -> Path:
        """Write the checkpoint atomically (temporary file in the same folder, then rename)."""
        path = Path(path)
        with atomic_path(path) as tmp:
            torch.save(self.state(), tmp)
        return path

    @classmethod
    def load(cls, path: str | Path, trainer: TrainerSettings | None = None) -> SamplerBank:
        """Rebuild a bank from `save`; a corrupt or foreign file raises CheckpointError."""
        path = Path(path)
        if not path.is_file():
            raise CheckpointError(f"bank checkpoint not found: {path}")
        try:
            state = torch.load(path, map_location="cpu", weights_only=True)
        except Exception as exc:  # noqa: BLE001 - torch raises many types on bad files
            first_line = (str(exc).strip().splitlines() or [""])[0]
            raise CheckpointError(
                f"corrupt bank checkpoint {path}: {type(exc).__name__}: {first_line}"
            ) from exc
        if not isinstance(state, dict) or state.get("format") != CHECKPOINT_FORMAT:
            raise CheckpointError(f"{path} is not a tamp_ll sampler-bank checkpoint")
        if state.get("version") != CHECKPOINT_VERSION:
            found = state.get("version")
            raise CheckpointError(
                f"{path} has checkpoint version {found}, expected {CHECKPOINT_VERSION}"
            )
        try:
            bank = cls(
                state["model_config"],
                state["nsrt_config"],
                state["aux_norm"],
                trainer,
                state["seed"],
                state["meta"],
            )
            bank.boxes = {k: (list(v[0]), list(v[1])) for k, v in state["boxes"].items()}
            bank.data_counts = dict(state["data_counts"])
            for table, kind, build in (
                (bank.specialized, "specialized", DiffusionSampler),
                (bank.generic, "generic", DiffusionSampler),
                (bank.nsrt, "nsrt", NSRTSampler),
            ):
                for key, packed in state[kind].items():
                    model = build(**packed["init"])
                    model.load_state_dict(packed["state_dict"])
                    model.eval()
                    table[key] = model
        except (KeyError, TypeError, ValueError, RuntimeError) as exc:
            message = str(exc).strip().splitlines()[0]
            raise CheckpointError(f"mismatched bank checkpoint {path}: {message}") from exc
        return bank


# ----- the planner's sampler ---------------------------------------------------------------
class _Candidates:
    """A batch of (params, predicted aux) from one reverse pass, handed out one at a time."""

    def __init__(self, params: np.ndarray, predicted_aux: np.ndarray) -> None:
        self.params, self.predicted_aux, self.next = params, predicted_aux, 0

    def pop(self) -> tuple[np.ndarray, np.ndarray] | None:
        if self.next >= len(self.params):
            return None
        i = self.next
        self.next += 1
        return self.params[i], self.predicted_aux[i]


class BankSampler(Sampler):
    """`sampler=uniform|specialized|generic|mixture|nsrt` over a bank's models."""

    def __init__(
        self,
        domain: Domain,
        mode: str = MIXTURE,
        checkpoint: str | None = None,
        bank: SamplerBank | None = None,
        candidate_batch_size: int | None = None,
    ) -> None:
        if mode not in MODES:
            raise ValueError(f"unknown sampler mode '{mode}' (choose from: {', '.join(MODES)})")
        if bank is None:
            if mode != UNIFORM and not checkpoint:
                raise ValueError(
                    f"sampler={mode} needs sampler.checkpoint=<path to a bank checkpoint>"
                )
            bank = SamplerBank.load(checkpoint) if checkpoint else SamplerBank()
        bank.check_compatible(domain)
        if mode == MIXTURE:
            missing = sorted(c for c in bank.boxes if c not in bank.aux_norm)
            if missing:
                raise CheckpointError(
                    f"bank has no aux normalization for {', '.join(missing)}; it is estimated "
                    "when the bank is trained (experiment=offline) or by experiment=aux_norm"
                )
        self.domain, self.mode, self.bank = domain, mode, bank
        self.candidate_batch_size = candidate_batch_size or bank.config.candidate_batch_size
        self._cache: dict[tuple[str, str, bytes], _Candidates] = {}
        self.last_weights: dict[str, float] = {}

    def reset(self) -> None:
        """Drop cached candidates (states of the previous problem)."""
        self._cache.clear()

    def describe(self) -> dict[str, Any]:
        """Mode and models, for logs."""
        return {"type": "BankSampler", "mode": self.mode, "models": sorted(self.bank.data_counts)}

    def _candidate(
        self, kind: str, key: str, model: DiffusionSampler, x: np.ndarray, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        cache_key = (kind, key, x.tobytes())
        batch = self._cache.get(cache_key)
        drawn = batch.pop() if batch is not None else None
        if drawn is None:
            generator = torch.Generator().manual_seed(int(rng.integers(2**62)))
            xs = np.repeat(x[None, :], self.candidate_batch_size, axis=0)
            params = model.sample(xs, generator)
            batch = self._cache[cache_key] = _Candidates(params, model.predict_aux(x, params))
            drawn = batch.pop()
            assert drawn is not None
        return drawn

    @staticmethod
    def _uniform(op: GroundOperator, rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(op.controller.low_array, op.controller.high_array)

    def sample(
        self, state: State, ground_op: GroundOperator, rng: np.random.Generator
    ) -> tuple[np.ndarray, str]:
        """Params and the component that produced them."""
        if self.mode == UNIFORM:
            return self._uniform(ground_op, rng), UNIFORM
        x = self.domain.features(state, ground_op.objects)
        spec = self.bank.specialized.get(ground_op.key)
        gen = self.bank.generic.get(ground_op.controller.name)
        if self.mode == NSRT:
            model = self.bank.nsrt.get(ground_op.key)
            if model is None:
                return self._uniform(ground_op, rng), UNIFORM
            return model.sample(x, rng)[0], NSRT
        if self.mode in (SPECIALIZED, GENERIC):
            model = spec if self.mode == SPECIALIZED else gen
            key = ground_op.key if self.mode == SPECIALIZED else ground_op.controller.name
            if model is None:
                return self._uniform(ground_op, rng), UNIFORM
            return self._candidate(self.mode, key, model, x, rng)[0], self.mode
        return self._mixture(state, ground_op, x, spec, gen, rng)

    def _mixture(
        self,
        state: State,
        op: GroundOperator,
        x: np.ndarray,
        spec: DiffusionSampler | None,
        gen: DiffusionSampler | None,
        rng: np.random.Generator,
    ) -> tuple[np.ndarray, str]:
        if spec is None:  # unknown type: fixed weights, no reliability estimate
            if gen is not None and rng.random() < UNKNOWN_TYPE_GENERIC_WEIGHT:
                self.last_weights = {GENERIC: UNKNOWN_TYPE_GENERIC_WEIGHT, UNIFORM: 0.5}
                return self._candidate(GENERIC, op.controller.name, gen, x, rng)[0], GENERIC
            self.last_weights = {GENERIC: 0.5, UNIFORM: 0.5} if gen is not None else {UNIFORM: 1.0}
            return self._uniform(op, rng), UNIFORM
        norm = self.bank.aux_norm[op.controller.name]
        candidates: dict[str, np.ndarray] = {}
        errors: dict[str, float] = {UNIFORM: uniform_error(len(norm))}
        for kind, key, model in ((SPECIALIZED, op.key, spec), (GENERIC, op.controller.name, gen)):
            if model is None:
                continue
            params, predicted = self._candidate(kind, key, model, x, rng)
            observed = self.domain.aux_signals(state, op, params)
            errors[kind] = aux_error(predicted, observed, norm)
            candidates[kind] = params
        self.last_weights = weights = mixture_weights(errors)
        names = list(weights)
        choice = names[int(rng.choice(len(names), p=np.array([weights[n] for n in names])))]
        if choice == UNIFORM:
            return self._uniform(op, rng), UNIFORM
        return candidates[choice], choice
