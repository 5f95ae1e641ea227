"""The model bank: every learned network, what it was fitted on, and its checkpoint.

Models live in tables by *kind* (`specialized`, `generic`, `nsrt`, or an aux variant such as
`specialized-distance`), each keyed by a sampler-model key (`Pick[book]`, `Pick`; see
`tamp_ll.core.keys`). The bank records the schema of every controller it has seen (parameter
names and box, feature names, aux width) and the domains its data came from, and refuses a
domain whose controllers mean something else.
"""

from __future__ import annotations

import zlib
from collections.abc import Iterable, Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from tamp_ll.core.interfaces import Domain, feature_group_of
from tamp_ll.core.io import atomic_path
from tamp_ll.core.keys import controller_key, generic_key
from tamp_ll.core.structs import GroundOperator
from tamp_ll.models.config import DiffusionConfig, NSRTConfig

if TYPE_CHECKING:
    from torch import nn

CHECKPOINT_FORMAT = "tamp_ll.model_bank"
CHECKPOINT_VERSION = 2
NSRT_KIND = "nsrt"
# aux_norm keys are controller keys (`Pick`), or per domain (`books|Pick`) where one bank
# serves several domains whose states differ (the lifelong stream).
NORM_DOMAIN_SEPARATOR = "|"


POOLINGS = ("specialized", "generic")  # a model per typed operator, or per controller
FAMILIES = ("diffusion", "nsrt")
AUX_TARGETS = ("geometric", "distance", "reconstruction")  # what a diffusion aux head predicts


class CheckpointError(ValueError):
    """A bank checkpoint that is missing, corrupt or does not fit the domain."""


@dataclass(frozen=True)
class ModelSpec:
    """One table of the bank: how its models pool data, their network and their aux target."""

    pooling: str = "specialized"
    family: str = "diffusion"
    aux: str = "geometric"

    def __post_init__(self) -> None:
        for value, options in (
            (self.pooling, POOLINGS),
            (self.family, FAMILIES),
            (self.aux, AUX_TARGETS),
        ):
            if value not in options:
                raise ValueError(
                    f"unknown model spec value '{value}' (choose from: {', '.join(options)})"
                )
        if self.family == NSRT_KIND and self.aux != "geometric":
            raise ValueError(f"NSRT models have no aux head (aux '{self.aux}')")

    @property
    def kind(self) -> str:
        """The table name: `specialized`, `generic`, `nsrt` or e.g. `generic-distance`."""
        if self.family == NSRT_KIND:
            return NSRT_KIND if self.pooling == "specialized" else f"{NSRT_KIND}-generic"
        return self.pooling if self.aux == "geometric" else f"{self.pooling}-{self.aux}"


SPECIALIZED = ModelSpec("specialized")
GENERIC = ModelSpec("generic")
NSRT = ModelSpec("specialized", "nsrt")
# Every table a bank can hold, by kind: the one map from a checkpoint's table name back to
# its spec (and so to the network class that rebuilds its models).
TABLE_SPECS: dict[str, ModelSpec] = {
    spec.kind: spec
    for spec in (
        ModelSpec(pooling, family, aux)
        for pooling in POOLINGS
        for family in FAMILIES
        for aux in AUX_TARGETS
        if family != NSRT_KIND or aux == "geometric"
    )
}


def spec_of_kind(kind: str) -> ModelSpec:
    """The spec of a bank table; an unknown kind raises CheckpointError."""
    spec = TABLE_SPECS.get(kind)
    if spec is None:
        raise CheckpointError(
            f"unknown bank table kind '{kind}' (choose from: {', '.join(TABLE_SPECS)})"
        )
    return spec


@dataclass(frozen=True)
class ControllerSchema:
    """What a controller's models read and write: params, features and aux signals."""

    param_names: tuple[str, ...]
    low: tuple[float, ...]
    high: tuple[float, ...]
    feature_names: tuple[str, ...]
    aux_dim: int

    @classmethod
    def of(cls, domain: Domain, ground_op: GroundOperator, aux_dim: int) -> ControllerSchema:
        """The schema of a ground operator's controller in a domain."""
        controller = ground_op.controller
        return cls(
            tuple(controller.param_names),
            tuple(float(v) for v in controller.low),
            tuple(float(v) for v in controller.high),
            tuple(domain.feature_names(ground_op)),
            int(aux_dim),
        )

    @property
    def feature_group(self) -> str:
        """The `features` group the models read (recorded in the feature names)."""
        return feature_group_of(self.feature_names)

    def differences(self, other: ControllerSchema) -> list[str]:
        """Names of the fields that differ."""
        return [f for f in asdict(self) if getattr(self, f) != getattr(other, f)]


def key_seed(seed: int, name: str) -> int:
    """A stable per-model seed (Python's hash() is salted per process)."""
    return (seed * 1_000_003 + zlib.crc32(name.encode())) % (2**31)


def model_family(kind: str) -> type[nn.Module]:
    """The network class of a bank table (imported here: Lightning is slow to import, and a
    run with a uniform or hand-crafted sampler never needs it)."""
    if spec_of_kind(kind).family == NSRT_KIND:
        from tamp_ll.models.nsrt import NSRTModel

        return NSRTModel
    from tamp_ll.models.diffusion import DiffusionModel

    return DiffusionModel


class ModelBank:
    """Tables of models by kind and key, their schemas, aux normalization and data counts."""

    def __init__(
        self,
        model_config: Mapping[str, Any] | None = None,
        nsrt_config: Mapping[str, Any] | None = None,
        aux_norm: Mapping[str, Iterable[float]] | None = None,
        seed: int = 0,
        meta: Mapping[str, Any] | None = None,
    ) -> None:
        self.model_config = dict(model_config or {})
        self.nsrt_config = dict(nsrt_config or {})
        self.config = DiffusionConfig.from_dict(self.model_config)  # validates early
        self.nsrt = NSRTConfig.from_dict(self.nsrt_config)
        self.aux_norm: dict[str, np.ndarray] = {
            k: np.asarray(v, dtype=float) for k, v in (aux_norm or {}).items()
        }
        self.seed = seed
        self.meta = dict(meta or {})
        self.tables: dict[str, dict[str, nn.Module]] = {}
        self.schemas: dict[str, ControllerSchema] = {}
        self.domains: set[str] = set()
        self.data_counts: dict[str, int] = {}

    # ----- tables ---------------------------------------------------------------------
    def get(self, kind: str, key: str) -> nn.Module | None:
        """The model of `kind` for `key`, or None."""
        return self.tables.get(kind, {}).get(key)

    def put(self, kind: str, key: str, model: nn.Module) -> None:
        """Store a (fitted) model."""
        self.tables.setdefault(kind, {})[key] = model

    def models(self) -> list[tuple[str, str, nn.Module]]:
        """(kind, key, model) for every model, sorted."""
        return [
            (k, key, m) for k in sorted(self.tables) for key, m in sorted(self.tables[k].items())
        ]

    def __len__(self) -> int:
        return sum(len(t) for t in self.tables.values())

    def norm_for(self, domain_name: str, controller_key: str) -> np.ndarray | None:
        """n_d of a controller as used in a domain (`<domain>|<key>`), else the shared one,
        else the mean over the domains that have one: a domain whose tasks never used a shared
        controller (a household family without Grasp) has no estimate of its own."""
        qualified = self.aux_norm.get(f"{domain_name}{NORM_DOMAIN_SEPARATOR}{controller_key}")
        if qualified is not None:
            return qualified
        shared = self.aux_norm.get(controller_key)
        if shared is not None:
            return shared
        suffix = f"{NORM_DOMAIN_SEPARATOR}{controller_key}"
        others = [v for k, v in sorted(self.aux_norm.items()) if k.endswith(suffix)]
        return np.mean(others, axis=0) if others else None

    def model_seed(self, kind: str, key: str) -> int:
        """The seed a new model of (kind, key) is initialized and fitted with."""
        return key_seed(self.seed, f"{kind}:{key}")

    # ----- schemas and compatibility --------------------------------------------------
    def register(self, domain_name: str, controller_key: str, schema: ControllerSchema) -> None:
        """Record data from a domain for a controller; a conflicting schema is an error."""
        known = self.schemas.get(controller_key)
        if known is not None and known != schema:
            fields = ", ".join(known.differences(schema))
            raise CheckpointError(
                f"controller {controller_key} of domain {domain_name} differs from the one "
                f"the models were fitted on ({fields})"
            )
        self.schemas[controller_key] = schema
        self.domains.add(domain_name)

    def check_compatible(self, domain: Domain, example_ops: Iterable[GroundOperator] = ()) -> None:
        """Refuse a domain whose controllers differ from the bank's or share none with it.

        `example_ops` (ground operators of one of the domain's tasks) also checks feature
        schemas; without them, parameter names and boxes are checked.
        """
        if not self.schemas:
            return
        keys = {controller_key(domain, c): c for c in domain.controllers}
        # A domain scoped to its own models (lifelong.model_scope=domain) shares none with
        # the stream's earlier domains until its first update.
        if domain.model_scope is None and not set(keys) & set(self.schemas):
            raise CheckpointError(
                f"the bank was fitted on {', '.join(sorted(self.domains))} "
                f"(controllers {', '.join(sorted(self.schemas))}), which share no controller "
                f"with domain {domain.name} ({', '.join(sorted(keys))})"
            )
        groups = {self.schemas[k].feature_group for k in keys if k in self.schemas}
        if groups - {domain.feature_group}:
            raise CheckpointError(
                f"the bank's models read features={', '.join(sorted(groups))}; this run uses "
                f"features={domain.feature_group} (train a bank under it, or choose "
                f"features={min(groups)})"
            )
        for key, controller in keys.items():
            schema = self.schemas.get(key)
            if schema is None:
                continue
            box = (
                tuple(float(v) for v in controller.low),
                tuple(float(v) for v in controller.high),
            )
            if tuple(controller.param_names) != schema.param_names or box != (
                schema.low,
                schema.high,
            ):
                raise CheckpointError(
                    f"the bank was fitted with a different {key} parameter box "
                    f"({list(schema.low)}..{list(schema.high)}) than domain {domain.name} uses "
                    f"({list(controller.low)}..{list(controller.high)})"
                )
        for op in example_ops:
            key = generic_key(domain, op)
            schema = self.schemas.get(key)
            if schema is not None and tuple(domain.feature_names(op)) != schema.feature_names:
                raise CheckpointError(
                    f"the bank's {key} models read features {len(schema.feature_names)} wide; "
                    f"domain {domain.name} gives {len(domain.feature_names(op))} "
                    f"({op.name})"
                )

    # ----- checkpoints ----------------------------------------------------------------
    def state(self) -> dict[str, Any]:
        """Everything needed to rebuild the bank, as plain Python and tensors."""

        def pack(model: Any) -> dict[str, Any]:  # a DiffusionModel or an NSRTModel
            init = model.init_args if hasattr(model, "init_args") else dict(model.hparams)
            optimizers = _optimizer_states(model)
            return {"init": init, "state_dict": model.state_dict(), "optimizers": optimizers}

        return {
            "format": CHECKPOINT_FORMAT,
            "version": CHECKPOINT_VERSION,
            "model_config": self.model_config,
            "nsrt_config": self.nsrt_config,
            "aux_norm": {k: v.tolist() for k, v in self.aux_norm.items()},
            "seed": self.seed,
            "meta": self.meta,
            "schemas": {k: asdict(s) for k, s in self.schemas.items()},
            "domains": sorted(self.domains),
            "data_counts": self.data_counts,
            "tables": {
                kind: {key: pack(m) for key, m in table.items()}
                for kind, table in self.tables.items()
            },
        }

    def save(self, path: str | Path) -> Path:
        """Write the checkpoint atomically (temporary file in the same folder, then rename)."""
        path = Path(path)
        with atomic_path(path) as tmp:
            import torch

            torch.save(self.state(), tmp)
        return path

    @classmethod
    def from_state(cls, state: Mapping[str, Any], origin: str = "checkpoint") -> ModelBank:
        """Rebuild a bank from `state()`; a foreign or mismatched state raises CheckpointError."""
        if not isinstance(state, Mapping) or state.get("format") != CHECKPOINT_FORMAT:
            raise CheckpointError(f"{origin} is not a tamp_ll model-bank checkpoint")
        if state.get("version") != CHECKPOINT_VERSION:
            raise CheckpointError(
                f"{origin} has checkpoint version {state.get('version')}, "
                f"expected {CHECKPOINT_VERSION}"
            )
        try:
            bank = cls(
                state["model_config"],
                state["nsrt_config"],
                state["aux_norm"],
                state["seed"],
                state["meta"],
            )
            bank.schemas = {k: _schema(fields) for k, fields in state["schemas"].items()}
            bank.domains = set(state["domains"])
            bank.data_counts = dict(state["data_counts"])
            for kind, table in state["tables"].items():
                for key, packed in table.items():
                    model = model_family(kind)(**packed["init"])
                    model.load_state_dict(packed["state_dict"])
                    _restore_optimizer_states(model, packed["optimizers"])
                    model.eval()
                    bank.put(kind, key, model)
        except (KeyError, TypeError, ValueError, RuntimeError) as exc:
            message = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
            raise CheckpointError(f"mismatched bank checkpoint {origin}: {message}") from exc
        return bank

    @classmethod
    def load(cls, path: str | Path) -> ModelBank:
        """Rebuild a bank from `save`; a missing, corrupt or foreign file raises CheckpointError."""
        path = Path(path)
        if path.is_dir():
            raise CheckpointError(f"bank checkpoint {path} is a directory: name its bank.pt")
        if not path.is_file():
            raise CheckpointError(f"bank checkpoint not found: {path}")
        try:
            import torch

            state = torch.load(path, map_location="cpu", weights_only=True)
        except Exception as exc:  # torch raises many types on bad files
            raise CheckpointError(
                f"corrupt bank checkpoint {path}: not a readable torch file ({type(exc).__name__})"
            ) from exc
        return cls.from_state(state, str(path))


def _schema(fields: Mapping[str, Any]) -> ControllerSchema:
    """A schema from its checkpointed fields (lists back to tuples)."""
    values: dict[str, Any] = {f: tuple(v) if isinstance(v, list) else v for f, v in fields.items()}
    return ControllerSchema(**values)


def _optimizer_states(model: Any) -> dict[str, Any]:
    """Adam states of a model's trainable parts (None where it was never fitted)."""
    if hasattr(model, "regressor"):  # an NSRTModel: two networks, two optimizers
        return {
            "regressor": model.regressor.optimizer_state,
            "classifier": model.classifier.optimizer_state,
        }
    return {"model": getattr(model, "optimizer_state", None)}


def _restore_optimizer_states(model: Any, states: Mapping[str, Any]) -> None:
    if hasattr(model, "regressor"):
        model.regressor.optimizer_state = states.get("regressor")
        model.classifier.optimizer_state = states.get("classifier")
    else:
        model.optimizer_state = states.get("model")
