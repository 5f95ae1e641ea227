"""`experiment=aux_norm`: estimate (or read from the cache) the per-controller aux normalization."""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

from omegaconf import DictConfig

from tamp_ll.core.io import write_json_atomic
from tamp_ll.core.settings import settings_from
from tamp_ll.experiments.common import ConfigError, build_domain, seed_everything
from tamp_ll.learning.aux_norm import (
    AuxNormSettings,
    domain_set_key,
    format_norms,
    load_or_estimate,
)

log = logging.getLogger(__name__)


def aux_norm_settings(cfg: DictConfig) -> AuxNormSettings:
    """`cfg.aux_norm` without the cache location."""
    values = {k: v for k, v in cfg.aux_norm.items() if k != "cache_dir"}
    try:
        return settings_from(AuxNormSettings, values, "aux_norm")
    except (TypeError, ValueError) as exc:
        raise ConfigError(str(exc)) from exc


def run(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Write aux_norm.json into the run directory (the cache keeps it for later runs)."""
    domain = build_domain(cfg)
    seed = int(cfg.seed)
    seed_everything(seed, cfg.torch_threads)
    norms, path, cached = load_or_estimate(
        domain, seed, cfg.aux_norm.cache_dir, aux_norm_settings(cfg)
    )
    summary = {
        "experiment": "aux_norm",
        "domain_set": domain_set_key(domain),
        "seed": seed,
        "norms": {k: v.tolist() for k, v in norms.items()},
        "cache": {"path": str(path), "hit": cached},
    }
    write_json_atomic(run_dir / "aux_norm.json", summary)
    log.info("aux normalization (%s): %s", "cached" if cached else "estimated", format_norms(norms))
    return summary
