"""Fitting and updating the bank's models from transition data with an update strategy."""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, NamedTuple

import numpy as np
from torch import nn

from tamp_ll.core.structs import Controller
from tamp_ll.learning.dataset import TransitionDataset
from tamp_ll.learning.strategies import RetrainStrategy, UpdateStrategy
from tamp_ll.models.bank import ControllerSchema, ModelBank, ModelSpec
from tamp_ll.models.config import TrainerSettings
from tamp_ll.models.diffusion import DiffusionModel
from tamp_ll.models.fitting import Holdout, recording_losses, seeded_init
from tamp_ll.models.nsrt import NSRTModel

Arrays = dict[str, np.ndarray]
SCRATCH = RetrainStrategy()  # offline fits: fresh models on all data
# The loss curve of each `fit_module` call of a model's fit, by family, in call order.
HOLDOUT_CURVE = "holdout_loss"  # a diffusion fit's held-out loss per epoch, after its loss
CURVE_NAMES = {
    "diffusion": ("loss", HOLDOUT_CURVE),
    "nsrt": ("regressor_loss", "classifier_loss"),
}


@dataclass(frozen=True)
class ModelUpdate:
    """What one model's update did (`entry()` is its `cycles.jsonl` entry)."""

    model: str  # "kind:key"
    fresh: bool  # fitted from scratch (new model, or retrain)
    new_records: int
    old_records: int
    epochs: int
    steps: int
    seconds: float
    # curve name -> mean loss per epoch (NSRT: regressor, then classifier if fitted; with a
    # held-out split, `holdout_loss` after the training curve)
    curves: dict[str, list[float]] = field(default_factory=dict)
    holdout_records: int = 0  # rows held out of this fit (model.holdout_fraction)

    def losses(self) -> dict[str, float]:
        """Each curve's first and final epoch loss, as `<curve>_first` / `<curve>_final`, and
        the held-out curve's best as `holdout_loss_best`."""
        out = {}
        for name, curve in self.curves.items():
            if curve:
                out[f"{name}_first"], out[f"{name}_final"] = curve[0], curve[-1]
        if self.curves.get(HOLDOUT_CURVE):
            out[f"{HOLDOUT_CURVE}_best"] = min(self.curves[HOLDOUT_CURVE])
        return out

    def entry(self) -> dict[str, Any]:
        """The `cycles.jsonl` entry: counts, timing and the first / final losses (the whole
        curves go to the run's logger); `holdout_records` only with a held-out split."""
        skip = ("curves",) if self.holdout_records else ("curves", "holdout_records")
        fields = {k: v for k, v in self.__dict__.items() if k not in skip}
        return {**fields, **self.losses()}


class Fitted(NamedTuple):
    """One fit's outcome, from whichever process ran it."""

    model: nn.Module
    steps: int
    seconds: float
    curves: dict[str, list[float]]


def keys_with_data(data: TransitionDataset, spec: ModelSpec, field: str) -> list[str]:
    """The model keys of a table that have at least one record passing `field`."""
    if spec.pooling == "specialized":
        return [k for k in data.keys if data.count(k, field) > 0]
    return [c for c in data.controllers if sum(data.count(k, field) for k in data.keys_of(c)) > 0]


def _select(data: TransitionDataset | None, spec: ModelSpec, key: str, field: str) -> Arrays | None:
    """A table key's arrays passing a filter (None where the dataset has none)."""
    if data is None:
        return None
    try:
        arrays = (
            data.select(key, field)
            if spec.pooling == "specialized"
            else data.select_generic(key, field)
        )
    except KeyError:
        return None
    return arrays if len(arrays["x"]) else None


def _row_ids(data: TransitionDataset, spec: ModelSpec, key: str, field: str) -> np.ndarray:
    """Stable ids of the rows `_select` gives, in its order."""
    if spec.pooling == "specialized":
        return data.row_ids(key, field)
    return data.row_ids_generic(key, field)


def aux_target(spec: ModelSpec, arrays: Arrays) -> np.ndarray:
    """What the model's aux head learns to predict."""
    if spec.aux == "geometric":
        return arrays["z"]
    if spec.aux == "reconstruction":
        return arrays["x"]
    if spec.aux == "distance":
        distance = arrays["distance"][:, None]
        if np.isnan(distance).any():
            raise ValueError("the distance aux target needs a domain with aux_distance")
        return distance
    raise ValueError(f"unknown aux target {spec.aux}")


def _merge(*arrays: Arrays | None) -> Arrays:
    """Row-wise concatenation of the sets that are not None (in order)."""
    parts = [a for a in arrays if a is not None]
    return {f: np.concatenate([p[f] for p in parts]) for f in parts[0]}


def _rows(arrays: Arrays, index: np.ndarray) -> Arrays:
    return {f: v[index] for f, v in arrays.items()}


def update_bank(
    bank: ModelBank,
    new: TransitionDataset,
    old: TransitionDataset | None,
    specs: Sequence[ModelSpec],
    controllers: Mapping[str, Controller],
    strategy: UpdateStrategy = SCRATCH,
    positives: str = "positive",
    trainer: TrainerSettings | None = None,
    salt: str = "",
    workers: int = 1,
) -> list[ModelUpdate]:
    """Update (or create) every model of `specs` whose key has new positives.

    `controllers` maps controller keys to controllers (parameter boxes); `positives` is the
    record filter the samplers learn from (`positive` includes partial plans, `success` not);
    `salt` varies the fit seeds between updates of a stream (empty for offline fits);
    `workers` > 1 fits the models in that many processes (the same models: fits are seeded).
    """
    jobs = prepare_updates(bank, new, old, specs, controllers, strategy, positives, salt)
    return apply_updates(bank, jobs, fit_jobs(jobs, trainer, workers))


def prepare_updates(
    bank: ModelBank,
    new: TransitionDataset,
    old: TransitionDataset | None,
    specs: Sequence[ModelSpec],
    controllers: Mapping[str, Controller],
    strategy: UpdateStrategy = SCRATCH,
    positives: str = "positive",
    salt: str = "",
) -> list[_FitJob]:
    """The fits `update_bank` runs, prepared here (schemas registered in `bank`), so that the
    fits of several banks can share one pool of workers (`fit_jobs`, then `apply_updates`)."""
    jobs: list[_FitJob] = []
    for spec in specs:
        for key in keys_with_data(new, spec, positives):
            controller_key = new.controller_of[key] if spec.pooling == "specialized" else key
            controller = controllers[controller_key]
            if controller.dim == 0:
                continue  # abstract-only operators (Open, Lock): no parameters to learn
            _register(bank, new, controller_key, controller, spec, key, positives)
            start = time.perf_counter()
            prepare = _prepare_nsrt if spec.family == "nsrt" else _prepare_diffusion
            job = prepare(bank, spec, key, new, old, controller, strategy, positives, salt)
            jobs.append(replace(job, prepare_s=time.perf_counter() - start))
    return jobs


def apply_updates(
    bank: ModelBank, jobs: Sequence[_FitJob], fitted: Sequence[Fitted]
) -> list[ModelUpdate]:
    """Put the fitted models of `prepare_updates`'s jobs into the bank; their reports."""
    reports = []
    for job, done in zip(jobs, fitted, strict=True):
        bank.put(job.kind, job.key, done.model)
        bank.data_counts[f"{job.kind}:{job.key}"] = job.data_count
        seconds = job.prepare_s + done.seconds
        reports.append(replace(job.report, steps=done.steps, seconds=seconds, curves=done.curves))
    return reports


@dataclass(frozen=True)
class _FitJob:
    """One model's fit, prepared from the data in this process; it runs in any process."""

    kind: str
    key: str
    model: nn.Module
    fit_args: tuple[Any, ...]  # `model.fit(*fit_args, trainer)`
    report: ModelUpdate  # steps and seconds are filled in after the fit
    data_count: int
    expected_steps: int  # gradient steps the fit will take (its cost, for dispatch order)
    curve_names: tuple[str, ...]  # CURVE_NAMES of the model's family
    prepare_s: float = 0.0
    fit_kwargs: dict[str, Any] = field(default_factory=dict)  # e.g. the fit's `holdout`


def _run_fit(job: _FitJob, trainer: TrainerSettings | None, torch_threads: int) -> Fitted:
    """The fitted model, its gradient steps, seconds and loss curves; seeded, so any process
    gives the same model (recording the losses changes no weight)."""
    import torch

    torch.set_num_threads(torch_threads)
    start = time.perf_counter()
    with recording_losses() as curves:
        steps = job.model.fit(*job.fit_args, trainer, **job.fit_kwargs)
    seconds = time.perf_counter() - start
    # NSRT without negatives fits no classifier: fewer curves than names
    return Fitted(job.model, steps, seconds, dict(zip(job.curve_names, curves, strict=False)))


def _loader_steps(datamodule: Any) -> int:
    """Gradient steps of one epoch of a DataModule's pre-batched loader."""
    return len(datamodule.train_dataloader())


def dispatch_order(expected_steps: Sequence[int]) -> list[int]:
    """Job positions, longest fit first (ties in job order): the longest-processing-time
    rule, so the last fits to start are short ones and the workers finish together."""
    return sorted(range(len(expected_steps)), key=lambda i: (-expected_steps[i], i))


def fit_jobs(
    jobs: Sequence[_FitJob], trainer: TrainerSettings | None, workers: int = 1
) -> list[Fitted]:
    """Run the fits here (`workers` 1) or in that many loky processes; results in job order.

    Fits are seeded and independent, so neither the process nor the order changes a model.
    """
    import torch

    threads = torch.get_num_threads()
    if workers <= 1 or len(jobs) <= 1:
        return [_run_fit(job, trainer, threads) for job in jobs]
    from joblib import Parallel, delayed

    order = dispatch_order([job.expected_steps for job in jobs])
    # One fit per task (no auto-batching), handed out longest first.
    runner = Parallel(n_jobs=min(workers, len(jobs)), backend="loky", batch_size=1)
    fitted = runner(delayed(_run_fit)(jobs[i], trainer, threads) for i in order)
    by_position = dict(zip(order, fitted, strict=True))
    return [by_position[i] for i in range(len(jobs))]


def _register(
    bank: ModelBank,
    data: TransitionDataset,
    controller_key: str,
    controller: Controller,
    spec: ModelSpec,
    key: str,
    positives: str,
) -> None:
    """Record the controller's schema and the domains of the data (conflicts are errors)."""
    arrays = _select(data, spec, key, positives)
    assert arrays is not None
    schema = ControllerSchema(
        tuple(controller.param_names),
        tuple(float(v) for v in controller.low),
        tuple(float(v) for v in controller.high),
        tuple(data.feature_names.get(controller_key, ())),
        int(arrays["z"].shape[1]),
    )
    for domain in sorted(set(arrays["domain"].tolist())):
        bank.register(domain, controller_key, schema)


@dataclass(frozen=True)
class _Plan:
    """Which data one model update reads and how long it trains."""

    fresh: bool
    new: Arrays
    old: Arrays | None  # None: no old data in this update
    new_ids: np.ndarray | None = None  # stable row ids (with a held-out split only)
    old_ids: np.ndarray | None = None


def _mix64(values: np.ndarray) -> np.ndarray:
    """SplitMix64's finalizer: a bijective scramble of uint64 values."""
    values = (values ^ (values >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    values = (values ^ (values >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return values ^ (values >> np.uint64(31))


def holdout_rows(ids: np.ndarray, fraction: float, seed: int) -> np.ndarray:
    """Which rows (one row of stable integer ids each) are held out: a hash of (seed, id)
    below `fraction`, so a row is held out of every fit of a run alike, whatever the update."""
    hashed = np.full(len(ids), np.uint64(seed & 0xFFFFFFFFFFFFFFFF), dtype=np.uint64)
    with np.errstate(over="ignore"):
        for column in np.asarray(ids, dtype=np.int64).T:
            hashed = _mix64(hashed ^ column.astype(np.uint64))
    return (hashed >> np.uint64(11)).astype(np.float64) / float(2**53) < fraction


def _split(rows: Arrays | None, ids: np.ndarray | None, fraction: float, seed: int):
    """(training rows, held-out rows) of one set; a set the split would empty keeps all."""
    if rows is None or ids is None or fraction <= 0:
        return rows, None
    held = holdout_rows(ids, fraction, seed)
    if not held.any() or held.all():
        return rows, None
    return _rows(rows, np.flatnonzero(~held)), _rows(rows, np.flatnonzero(held))


def _plan(
    bank: ModelBank,
    spec: ModelSpec,
    key: str,
    new: TransitionDataset,
    old: TransitionDataset | None,
    strategy: UpdateStrategy,
    positives: str,
    with_ids: bool = False,
) -> _Plan:
    """A new model is fitted from scratch on everything; an existing one per the strategy.
    `with_ids`: the rows' stable ids come too (for a held-out split)."""
    new_rows = _select(new, spec, key, positives)
    assert new_rows is not None
    old_rows = _select(old, spec, key, positives)
    new_ids = _row_ids(new, spec, key, positives) if with_ids else None
    exists = bank.get(spec.kind, key) is not None
    old_ids = None
    # ids of the old rows: for a held-out split, or for the strategy's pick of them
    if old_rows is not None and (with_ids or (exists and strategy.uses_old)):
        assert old is not None
        old_ids = _row_ids(old, spec, key, positives)
    if not exists:
        return _Plan(True, new_rows, old_rows, new_ids, old_ids)
    if old_rows is not None and strategy.uses_old:
        assert old_ids is not None
        index = strategy.old_rows(old_ids, bank.seed, f"{spec.kind}:{key}")
        old_rows, old_ids = _rows(old_rows, index), old_ids[index]
    else:
        old_rows, old_ids = None, None
    return _Plan(not strategy.warm_start, new_rows, old_rows, new_ids, old_ids)


def _fit_seed(bank: ModelBank, kind: str, key: str, salt: str) -> int:
    return bank.model_seed(kind, f"{key}@{salt}" if salt else key)


def _num(rows: Arrays | None) -> int:
    return 0 if rows is None else len(rows["x"])


def _prepare_diffusion(
    bank: ModelBank,
    spec: ModelSpec,
    key: str,
    new: TransitionDataset,
    old: TransitionDataset | None,
    controller: Controller,
    strategy: UpdateStrategy,
    positives: str,
    salt: str,
) -> _FitJob:
    kind, config = spec.kind, bank.config
    fraction = float(config.holdout_fraction)
    plan = _plan(bank, spec, key, new, old, strategy, positives, with_ids=fraction > 0)
    # The held-out rows leave the fit's data before anything is fitted to it (ranges too).
    train_new, held_new = _split(plan.new, plan.new_ids, fraction, bank.seed)
    train_old, held_old = _split(plan.old, plan.old_ids, fraction, bank.seed)
    held = [r for r in (held_old, held_new) if r is not None]
    plan = replace(plan, new=train_new, old=train_old)
    seed = _fit_seed(bank, kind, key, salt)
    model = bank.get(kind, key)
    if plan.fresh:
        model = seeded_init(
            seed,
            DiffusionModel,
            x_dim=plan.new["x"].shape[1],
            phi_dim=controller.dim,
            z_dim=aux_target(spec, plan.new).shape[1],
            param_low=list(controller.low),
            param_high=list(controller.high),
            config=bank.model_config,
        )
    assert isinstance(model, DiffusionModel)
    if plan.fresh or strategy.refit_ranges:  # a new model always needs its ranges
        everything = _merge(plan.old, plan.new)
        model.fit_ranges(everything["x"], aux_target(spec, everything))

    def tensors(rows: Arrays | None):  # scaled tensor triple or None
        if rows is None:
            return None
        return model.training_tensors(rows["x"], rows["phi"], aux_target(spec, rows))

    if plan.fresh:
        datamodule = strategy.scratch_datamodule(
            tensors(plan.new), tensors(plan.old), config.batch_size, seed
        )
        epochs = config.epochs
    else:
        datamodule = strategy.datamodule(
            tensors(plan.new), tensors(plan.old), config.batch_size, seed
        )
        epochs = strategy.epochs(config.epochs, config.replay_epochs)
    holdout = None
    if held:
        rows = _merge(*held)
        # The held-out loss's step draws and noise: fixed per model and run, not per update.
        holdout = Holdout(tensors(rows), bank.model_seed(kind, key), config.early_stopping_patience)
    report = ModelUpdate(
        f"{kind}:{key}", plan.fresh, _num(plan.new), _num(plan.old), epochs, 0, 0.0
    )
    return _FitJob(
        kind,
        key,
        model,
        (datamodule, epochs, seed),
        replace(report, holdout_records=sum(_num(r) for r in held)),
        _num(plan.new) + _num(_select(old, spec, key, positives)),
        epochs * _loader_steps(datamodule),
        CURVE_NAMES["diffusion"],
        fit_kwargs={"holdout": holdout} if holdout is not None else {},
    )


def _negatives(
    rng: np.random.Generator, negatives: Arrays | None, num_positives: int, per_positive: int
) -> Arrays | None:
    """At most `per_positive` failed samples per success, at random."""
    if negatives is None:
        return None
    keep = min(len(negatives["x"]), per_positive * num_positives)
    if keep == 0:
        return None
    chosen = rng.choice(len(negatives["x"]), size=keep, replace=False)
    return _rows(negatives, chosen)


def _prepare_nsrt(
    bank: ModelBank,
    spec: ModelSpec,
    key: str,
    new: TransitionDataset,
    old: TransitionDataset | None,
    controller: Controller,
    strategy: UpdateStrategy,
    positives: str,
    salt: str,
) -> _FitJob:
    """Regressor on successes; classifier on successes vs (subsampled) failed samples."""
    kind, cfg = spec.kind, bank.nsrt
    plan = _plan(bank, spec, key, new, old, strategy, positives)
    seed = _fit_seed(bank, kind, key, salt)
    rng = np.random.default_rng(seed)
    new_neg = _select(new, spec, key, "failed")
    old_neg = _select(old, spec, key, "failed") if plan.old is not None or plan.fresh else None
    model = bank.get(kind, key)
    if plan.fresh:
        model = seeded_init(
            seed,
            NSRTModel,
            plan.new["x"].shape[1],
            controller.dim,
            list(controller.low),
            list(controller.high),
            bank.nsrt_config,
        )
    assert isinstance(model, NSRTModel)
    if plan.fresh or strategy.refit_ranges:  # a new model always needs its ranges
        # Input ranges cover the failed samples too: the classifier reads them.
        ranged = [r for r in (plan.old, plan.new, old_neg, new_neg) if r is not None]
        model.fit_ranges(np.concatenate([r["x"] for r in ranged]))
    per_positive = cfg.max_negatives_per_positive
    new_neg = _negatives(rng, new_neg, _num(plan.new), per_positive)
    old_neg = _negatives(rng, old_neg, _num(plan.old), per_positive)

    def regressor_tensors(rows: Arrays | None):
        return None if rows is None else model.regressor_tensors(rows["x"], rows["phi"])

    def classifier_tensors(pos: Arrays | None, neg: Arrays | None):
        parts = [(rows, label) for rows, label in ((pos, 1.0), (neg, 0.0)) if rows is not None]
        if not parts:
            return None
        rows = _merge(*(p for p, _ in parts))
        labels = np.concatenate([np.full(len(p["x"]), label) for p, label in parts])
        return model.classifier_tensors(rows["x"], rows["phi"], labels)

    build = strategy.scratch_datamodule if plan.fresh else strategy.datamodule
    regressor_data = build(
        regressor_tensors(plan.new), regressor_tensors(plan.old), cfg.batch_size, seed
    )
    num_neg = _num(new_neg) + _num(old_neg)
    classifier_data = None
    if num_neg:
        classifier_data = build(
            classifier_tensors(plan.new, new_neg),
            classifier_tensors(plan.old, old_neg),
            cfg.batch_size,
            seed + 1,
        )
    if plan.fresh:
        epochs = (cfg.regressor_epochs, cfg.classifier_epochs)
    else:
        epochs = (
            strategy.epochs(cfg.regressor_epochs, cfg.replay_epochs),
            strategy.epochs(cfg.classifier_epochs, cfg.replay_epochs),
        )
    pos_weight = num_neg / (_num(plan.new) + _num(plan.old))
    return _FitJob(
        kind,
        key,
        model,
        (regressor_data, classifier_data, epochs, seed, pos_weight),
        ModelUpdate(f"{kind}:{key}", plan.fresh, _num(plan.new), _num(plan.old), epochs[0], 0, 0.0),
        _num(plan.new) + _num(_select(old, spec, key, positives)),
        epochs[0] * _loader_steps(regressor_data)
        + (epochs[1] * _loader_steps(classifier_data) if classifier_data is not None else 0),
        CURVE_NAMES["nsrt"],
    )
