"""The typed schema of every run config, registered in Hydra's ConfigStore.

Group options `planner=default`, `model=diffusion`, `nsrt=default` and `trainer=cpu` are the
settings dataclasses themselves (their defaults live once, in the dataclass), and each
experiment's section (`offline`, `visualize`, `lifelong`, `benchmark`) is a dataclass here.
A wrong type or an unknown key fails when Hydra composes the config; impossible values fail
in the experiments' `validate`, before anything is written.
"""

from __future__ import annotations

import dataclasses
import typing
from dataclasses import dataclass, field
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

from tamp_ll.domains.registry import PLANAR_MEMBERS
from tamp_ll.learning.aux_norm import AuxNormSettings
from tamp_ll.models.config import DiffusionConfig, NSRTConfig, TrainerSettings
from tamp_ll.planning.sesame import PlannerConfig


def mutable_schema(cls: type, extra: list[tuple[str, Any, Any]] = ()) -> type:
    """A non-frozen copy of a settings dataclass (OmegaConf makes frozen ones read-only)."""
    hints = typing.get_type_hints(cls)
    specs = []
    for f in dataclasses.fields(cls):
        if f.default_factory is not dataclasses.MISSING:
            specs.append((f.name, hints[f.name], field(default_factory=f.default_factory)))
        else:
            specs.append((f.name, hints[f.name], field(default=f.default)))
    specs += [(name, type_, field(default=default)) for name, type_, default in extra]
    return dataclasses.make_dataclass(f"{cls.__name__}Schema", specs)


PlannerSchema = mutable_schema(PlannerConfig)
DiffusionSchema = mutable_schema(DiffusionConfig)
NSRTSchema = mutable_schema(NSRTConfig)
TrainerSchema = mutable_schema(TrainerSettings)
# cache_dir is where the estimate is kept, not a setting of the estimate.
AuxNormSchema = mutable_schema(AuxNormSettings, [("cache_dir", str, "outputs/cache")])


@dataclass
class OfflineConfig:
    """`experiment=offline`: learn from K solved problems, evaluate on fresh ones."""

    num_train_problems: int = 200  # K: uniform-solved problems per domain (training data)
    max_train_attempts: int = 2000  # per domain; fewer than K solved in these is an error
    num_eval_problems: int = 30  # per domain (per member of a suite)
    eval_samplers: list[str] = field(
        default_factory=lambda: ["uniform", "nsrt", "specialized", "generic", "mixture"]
    )
    include_failures: bool = True  # keep failed samples (the NSRT classifier's negatives)
    max_other_records: int | None = None  # per problem, kept non-plan samples (null: all)
    bank_checkpoint: str | None = None  # evaluate an existing bank.pt instead of fitting
    # A finished lifelong run's dir: fit on each domain's records of its store (all of that
    # domain's problems) instead of collecting uniform demonstrations (learning/stream_data.py)
    train_from: str | None = None
    workers: int = 1  # processes collecting, fitting the models and planning the evaluation
    cache_demonstrations: bool = True  # reuse collected data from outputs/cache


@dataclass
class VisualizeConfig:
    """`experiment=visualize` (paper Figs. 2-3)."""

    num_collect_problems: int = 200  # problems whose uniform samples form the two datasets
    samples_per_collect_problem: int = 25
    num_eval_problems: int = 50  # fresh problems for the executed rates
    samples_per_eval_problem: int = 20
    mmd_bandwidth: float = 0.1  # RBF kernel on params scaled to [0, 1]
    mmd_max_points: int = 1500
    plot_max_points: int = 1500


@dataclass
class LifelongConfig:
    """`experiment=lifelong`: the stream of problems, updates every U problems."""

    domains: list[str] = field(default_factory=lambda: list(PLANAR_MEMBERS))
    domain_order: str = "shuffled"  # shuffled (by the seed) | fixed
    problems_per_domain: int = 500
    update_every: int = 50  # U
    workers: int = 1  # processes planning a cycle's problems and fitting its models (loky)
    partial_plan_positives: bool = True  # also learn from the longest partial plan
    max_other_records: int = 100  # per problem: kept non-positive samples (NSRT negatives)
    forgetting_eval: bool = False  # re-plan held-out problems of old domains after each block
    forgetting_problems: int = 20  # per domain
    # shared (the paper): one model per key over every domain of the stream, so generic
    # models pool all domains | domain: each domain's models are its own (generic per
    # controller and domain, as the offline study's single-domain samplers)
    model_scope: str = "shared"


@dataclass
class DiagnoseConfig:
    """`experiment=diagnose`: probes of the mixture's components at every call."""

    bank_checkpoint: str | None = None  # a bank.pt of experiment=offline
    num_problems: int = 20  # evaluation problems planned (the offline evaluation's stream)
    candidates: int = 5  # extra proposals drawn and simulated per component and call
    max_calls: int = 3000  # sampler calls probed (later calls are planned unprobed)
    # After each valid probed proposal of these controllers, this many base-sampler draws try
    # the skeleton's next step (0: off); counted apart from planning, with their own generator.
    next_step_probe_draws: int = 10
    next_step_controllers: list[str] = field(default_factory=lambda: ["NavigateTo"])


@dataclass
class VerifyConfig:
    """`experiment=verify`: re-execute the solved plans of a run (docs/household.md)."""

    run_dir: str | None = None  # a solve or lifelong run's directory (it holds plans.jsonl)
    drift_seconds: float = 2.0  # free simulation after the last step, for max_drift_m


@dataclass
class BenchmarkConfig:
    """`experiment=benchmark`: sampling, training and planning speed (docs/performance.md)."""

    sections: list[str] = field(
        default_factory=lambda: ["uniform", "sampling", "training", "side_by_side", "household"]
    )
    uniform_problems: int = 20  # books problems the uniform sampler plans
    batch_sizes: list[int] = field(default_factory=lambda: [1, 25, 1000])  # candidates per pass
    sampling_steps: list[int] = field(default_factory=lambda: [100, 50, 20, 10, 5])  # k
    repeats: int = 20  # timing repeats (the fastest counts)
    train_steps: int = 200  # gradient steps of the timed fit
    train_batch_size: int = 512
    side_by_side_train_problems: int = 100  # K of the bank trained for the side-by-side run
    side_by_side_eval_problems: int = 20
    side_by_side_repeats: int = 3  # timed runs per sampler, interleaved (the median counts)
    side_by_side_baseline: bool = True  # also the mixture with the 100-step torch sampler
    # household: the candidate cache at B = 1,000, M = 10 (default batch against auto)
    # (the cheapest family per problem; its mixture has models for 3 controllers)
    household_family: str = "boxing_books_up_for_storage"
    household_train_problems: int = 20  # K, solved by the hand-crafted sampler
    household_eval_problems: int = 20
    household_repeats: int = 3  # timed runs per sampler, interleaved (the median counts)


@dataclass
class RunConfig:
    """The root of every run's config."""

    seed: int = 0  # drives every random generator of the run
    torch_threads: int | None = 1  # torch intra-op threads (tiny networks: 1 is fastest)
    num_problems: int = 20  # experiment=solve
    render_plans: int = 1  # PNGs of the first N solved plans
    progress: bool = True  # tqdm progress bars
    resume: bool = False  # continue the run in hydra.run.dir (experiment=lifelong)
    runner: str = MISSING  # the experiment module (set by the experiment config)
    features: Any = MISSING  # conf/features/: the sampler feature group (name)
    domain: Any = MISSING
    sampler: Any = MISSING
    strategy: Any = MISSING
    logger: Any = MISSING
    planner: Any = MISSING
    model: Any = MISSING
    nsrt: Any = MISSING
    trainer: Any = MISSING
    aux_norm: AuxNormSchema = field(default_factory=AuxNormSchema)
    offline: OfflineConfig | None = None
    visualize: VisualizeConfig | None = None
    lifelong: LifelongConfig | None = None
    diagnose: DiagnoseConfig | None = None
    verify: VerifyConfig | None = None
    benchmark: BenchmarkConfig | None = None


def register_schemas() -> None:
    """Store the schemas in Hydra's ConfigStore and register `${run_id:}` (idempotent)."""
    from omegaconf import OmegaConf

    from tamp_ll.config.run_id import process_run_id

    if not OmegaConf.has_resolver("run_id"):
        # A short random id, fixed per process: default run dirs never collide.
        OmegaConf.register_new_resolver("run_id", process_run_id)
    store = ConfigStore.instance()
    store.store(name="run_schema", node=RunConfig)
    store.store(group="planner", name="default", node=PlannerSchema)
    store.store(group="model", name="diffusion", node=DiffusionSchema)
    store.store(group="nsrt", name="default", node=NSRTSchema)
    store.store(group="trainer", name="cpu", node=TrainerSchema)
    store.store(group="schema", name="planner", node=PlannerSchema)
    store.store(group="schema", name="trainer", node=TrainerSchema)
