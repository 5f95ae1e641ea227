"""`experiment=aux_norm`: estimate (or read from the cache) the per-controller aux normalization."""

from __future__ import annotations

import logging
from typing import Any

from omegaconf import DictConfig

from tamp_ll.core.io import write_json_atomic
from tamp_ll.core.seeding import seed_everything
from tamp_ll.experiments.common import (
    RunContext,
    build_aux_norm_settings,
    build_domain,
    check_task_generation,
    container,
)
from tamp_ll.learning.aux_norm import config_key, domain_set_key, format_norms, load_or_estimate

log = logging.getLogger(__name__)


def validate(cfg: DictConfig) -> None:
    """The domain builds and generates problems; the estimate's sizes are positive."""
    check_task_generation(build_domain(cfg))
    build_aux_norm_settings(cfg)


def run(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """Write aux_norm.json into the run directory (the cache keeps it for later runs)."""
    domain = build_domain(cfg)
    seed_everything(ctx.seed, cfg.torch_threads)
    key = config_key(domain, container(cfg.domain))
    norms, path, cached = load_or_estimate(
        domain, ctx.seed, cfg.aux_norm.cache_dir, build_aux_norm_settings(cfg), key
    )
    summary = {
        "experiment": "aux_norm",
        "domain_set": domain_set_key(domain),
        "domain_key": key,
        "norms": {k: v.tolist() for k, v in norms.items()},
        "cache": {"path": str(path), "hit": cached},
        **ctx.identity,
    }
    write_json_atomic(ctx.run_dir / "aux_norm.json", summary)
    log.info("aux normalization (%s): %s", "cached" if cached else "estimated", format_norms(norms))
    return summary
