"""Settings of the learned models and their fitting: the `model`, `nsrt` and `trainer` groups.

Plain dataclasses (no torch at import), registered as Hydra structured configs, so a wrong
type or an unknown key fails at composition and impossible values fail in `__post_init__`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from tamp_ll.core.settings import settings_from

TRAINER_ACCELERATORS = ("cpu", "gpu", "cuda", "auto")
# `lightning`: a `lightning.Trainer` per fit. `plain`: the same steps in a bare PyTorch loop,
# bit-identical on one CPU and without Lightning's per-step cost (docs/performance.md).
TRAINER_LOOPS = ("lightning", "plain")
# Lightning's precision names. `bf16-mixed` runs the forward pass under bf16 autocast (2.6x
# the steps/s on a CPU with bf16 matrix instructions; docs/performance.md); the plain loop
# honours the first two.
TRAINER_PRECISIONS = ("32-true", "bf16-mixed", "16-mixed", "bf16-true", "64-true")
PLAIN_PRECISIONS = ("32-true", "bf16-mixed")
SAMPLING_BACKENDS = ("numpy", "torch")  # the float32 NumPy pass, or the torch reference
DEFAULT_SAMPLING_STEPS = 10  # k: the reverse steps of a draw (chosen in docs/performance.md)
MAX_HOLDOUT_FRACTION = 0.5  # a held-out split larger than this leaves too little to train on


def _cuda_available() -> bool:
    import torch

    return bool(torch.cuda.is_available())


@dataclass(frozen=True)
class DiffusionConfig:
    """Hyperparameters of `conf/model/diffusion.yaml`."""

    hidden_dim: int = 256
    num_hidden_layers: int = 2
    num_diffusion_steps: int = 100
    cosine_s: float = 0.008
    beta_min: float = 1e-4
    beta_max: float = 0.9999
    learning_rate: float = 1e-3
    batch_size: int = 512
    epochs: int = 1000
    replay_epochs: int = 100
    aux_loss_weight: float = 1.0
    time_embedding_dim: int | None = None  # None: the feature dimension (at least 8)
    candidate_batch_size: int = 25
    # A held-out split (0: none, the paper's): each fit trains on the other rows and records
    # its held-out loss every epoch; a row is held out by its stable id, in every update alike.
    holdout_fraction: float = 0.0
    # With a held-out split: stop a fit after this many epochs without a better held-out
    # loss and keep its best epoch's weights (null: every epoch runs, the paper's protocol).
    early_stopping_patience: int | None = None
    # Sampling (run-time settings, not part of the trained network; docs/performance.md):
    sampling_steps: int | None = None  # k <= T strided steps; null: DEFAULT_SAMPLING_STEPS (<= T)
    sampling_eta: float = 1.0  # DDIM eta: 1 the DDPM posterior (k = T: ancestral), 0 deterministic
    sampling_backend: str = "numpy"  # numpy (fast float32 pass) | torch (the reference)

    def __post_init__(self) -> None:
        positive_ints = (
            "hidden_dim",
            "num_hidden_layers",
            "num_diffusion_steps",
            "batch_size",
            "epochs",
            "replay_epochs",
            "candidate_batch_size",
        )
        for name in positive_ints:
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value <= 0:
                raise ValueError(f"model.{name} must be a positive integer, got {value!r}")
        if self.time_embedding_dim is not None and self.time_embedding_dim <= 0:
            raise ValueError(
                f"model.time_embedding_dim must be positive or null, got {self.time_embedding_dim}"
            )
        positive_floats = ("learning_rate", "beta_min", "beta_max", "cosine_s")
        for name in positive_floats:
            value = getattr(self, name)
            if not math.isfinite(value) or value <= 0:
                raise ValueError(f"model.{name} must be a positive finite number, got {value}")
        if not self.beta_min < self.beta_max < 1.0:
            raise ValueError(
                f"model.beta_min < model.beta_max < 1 is needed, "
                f"got {self.beta_min}, {self.beta_max}"
            )
        if not math.isfinite(self.aux_loss_weight) or self.aux_loss_weight < 0:
            raise ValueError(f"model.aux_loss_weight must be >= 0, got {self.aux_loss_weight}")
        fraction = self.holdout_fraction
        if (
            isinstance(fraction, bool)
            or not isinstance(fraction, int | float)
            or not 0.0 <= fraction <= MAX_HOLDOUT_FRACTION
        ):
            raise ValueError(
                f"model.holdout_fraction must be a number in [0, {MAX_HOLDOUT_FRACTION}], "
                f"got {fraction!r}"
            )
        patience = self.early_stopping_patience
        if patience is not None:
            if not isinstance(patience, int) or isinstance(patience, bool) or patience <= 0:
                raise ValueError(
                    f"model.early_stopping_patience must be a positive integer or null, "
                    f"got {patience!r}"
                )
            if fraction == 0:
                raise ValueError(
                    "model.early_stopping_patience needs a held-out split: set "
                    "model.holdout_fraction > 0"
                )
        k = self.sampling_steps
        if k is not None and (
            not isinstance(k, int) or isinstance(k, bool) or not 1 <= k <= self.num_diffusion_steps
        ):
            raise ValueError(
                f"model.sampling_steps must be in [1, model.num_diffusion_steps = "
                f"{self.num_diffusion_steps}], got {self.sampling_steps}"
            )
        eta = self.sampling_eta
        if isinstance(eta, bool) or not isinstance(eta, int | float) or not 0.0 <= eta <= 1.0:
            raise ValueError(f"model.sampling_eta must be in [0, 1], got {eta!r}")
        if self.sampling_backend not in SAMPLING_BACKENDS:
            raise ValueError(
                f"unknown model.sampling_backend '{self.sampling_backend}' "
                f"(choose from: {', '.join(SAMPLING_BACKENDS)})"
            )

    @property
    def reverse_steps(self) -> int:
        """k, the reverse steps of one draw: sampling_steps, or the default capped at T."""
        if self.sampling_steps is not None:
            return self.sampling_steps
        return min(DEFAULT_SAMPLING_STEPS, self.num_diffusion_steps)

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> DiffusionConfig:
        """Build from a config mapping, naming any unknown or impossible value."""
        return settings_from(cls, values, "model")


@dataclass(frozen=True)
class NSRTConfig:
    """Hyperparameters of the NSRT baseline (`sampler=nsrt`)."""

    hidden_dim: int = 256
    num_hidden_layers: int = 2
    learning_rate: float = 1e-3
    batch_size: int = 512
    regressor_epochs: int = 1000
    classifier_epochs: int = 300
    replay_epochs: int = 100  # a replay update of the regressor or the classifier
    max_rejection_tries: int = 100
    max_negatives_per_positive: int = 4  # failed samples kept per success, at random
    min_log_variance: float = -10.0

    def __post_init__(self) -> None:
        positive_ints = (
            "hidden_dim",
            "num_hidden_layers",
            "batch_size",
            "regressor_epochs",
            "classifier_epochs",
            "replay_epochs",
            "max_rejection_tries",
        )
        for name in positive_ints:
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value <= 0:
                raise ValueError(f"nsrt.{name} must be a positive integer, got {value!r}")
        if (
            not isinstance(self.max_negatives_per_positive, int)
            or self.max_negatives_per_positive < 0
        ):
            raise ValueError(
                "nsrt.max_negatives_per_positive must be a non-negative integer, "
                f"got {self.max_negatives_per_positive!r}"
            )
        if not math.isfinite(self.learning_rate) or self.learning_rate <= 0:
            raise ValueError(f"nsrt.learning_rate must be positive, got {self.learning_rate}")

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> NSRTConfig:
        """Build from a config mapping, naming any unknown or impossible value."""
        return settings_from(cls, values, "nsrt")


@dataclass(frozen=True)
class TrainerSettings:
    """The `trainer` config group: where and how models are fitted."""

    accelerator: str = "cpu"
    devices: int = 1
    precision: str = "32-true"
    loop: str = "lightning"

    def __post_init__(self) -> None:
        if self.loop not in TRAINER_LOOPS:
            raise ValueError(
                f"unknown trainer.loop '{self.loop}' (choose from: {', '.join(TRAINER_LOOPS)})"
            )
        if self.precision not in TRAINER_PRECISIONS:
            raise ValueError(
                f"unknown trainer.precision '{self.precision}' "
                f"(choose from: {', '.join(TRAINER_PRECISIONS)})"
            )
        if self.loop == "plain" and (
            self.accelerator != "cpu" or self.devices != 1 or self.precision not in PLAIN_PRECISIONS
        ):
            raise ValueError(
                f"trainer.loop=plain fits on one CPU at {' or '.join(PLAIN_PRECISIONS)} "
                "precision; use trainer.loop=lightning for other accelerators, devices or "
                "precisions"
            )
        if self.accelerator not in TRAINER_ACCELERATORS:
            raise ValueError(
                f"unknown trainer.accelerator '{self.accelerator}' "
                f"(choose from: {', '.join(TRAINER_ACCELERATORS)})"
            )
        if not isinstance(self.devices, int) or isinstance(self.devices, bool) or self.devices < 1:
            raise ValueError(f"trainer.devices must be a positive integer, got {self.devices!r}")
        if self.accelerator in ("gpu", "cuda") and not _cuda_available():
            raise ValueError("trainer=gpu needs CUDA, but torch.cuda.is_available() is False")
