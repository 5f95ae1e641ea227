"""A toy dataset and bank fitted on the toy domain (success iff the param is >= 0.5)."""

from __future__ import annotations

import numpy as np

from tamp_ll.learning.dataset import TransitionDataset
from tamp_ll.learning.records import records_from_result
from tamp_ll.learning.updates import update_bank
from tamp_ll.models.bank import GENERIC, NSRT, SPECIALIZED, ModelBank
from tamp_ll.planning import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.uniform import UniformSampler
from tests.helpers.toy_domain import FILL, InOrderPlanner, ToyDomain

SMALL_MODEL = {
    "hidden_dim": 32,
    "num_diffusion_steps": 20,
    "candidate_batch_size": 8,
    "epochs": 20,
    "replay_epochs": 5,
}
SMALL_NSRT = {"hidden_dim": 16, "regressor_epochs": 20, "classifier_epochs": 20}
CONTROLLERS = {"Fill": FILL}


def toy_dataset(num_problems: int = 6, first: int = 0) -> tuple[ToyDomain, TransitionDataset]:
    """Uniform-sampler plans of problems [first, first + num_problems) on the toy domain."""
    domain = ToyDomain(2)
    planner = SeSamEPlanner(
        domain, PlannerConfig(max_samples_per_step=5), backend=InOrderPlanner(2)
    )
    dataset = TransitionDataset()
    for i in range(first, first + num_problems):
        task = domain.sample_task(np.random.default_rng(i))
        result = planner.solve(task, UniformSampler(), np.random.default_rng(100 + i))
        dataset.add(records_from_result(domain, task, result, problem=i))
    return domain, dataset


def toy_bank(seed: int = 3, specs=(SPECIALIZED, GENERIC, NSRT)) -> tuple[ToyDomain, ModelBank]:
    """A bank with the requested tables fitted from scratch on the toy dataset."""
    domain, dataset = toy_dataset()
    bank = ModelBank(SMALL_MODEL, SMALL_NSRT, aux_norm={"Fill": [0.4]}, seed=seed)
    update_bank(bank, dataset, None, list(specs), CONTROLLERS, positives="success")
    return domain, bank
