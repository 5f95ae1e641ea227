"""Per-controller aux normalization n_d, estimated by simulation (docs/architecture.md).

States come from base-sampler planning on fresh problems (uniform, or hand-crafted where
the domain has one: the states at which each controller is actually called); each gets
uniform params, and n_d is the RMS difference of the aux signals between random pairs.
"""

from __future__ import annotations

import hashlib
import json
import logging
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tamp_ll.core.interfaces import Domain
from tamp_ll.core.io import write_json_atomic
from tamp_ll.core.keys import generic_key
from tamp_ll.planning.sesame import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.base import make_base_sampler

log = logging.getLogger(__name__)
MIN_NORM = 1e-6  # a constant signal would otherwise divide by zero
ESTIMATOR_VERSION = 4  # part of the cache key: bump when the estimate changes
ABLATION_SEPARATOR = "#"  # `Pick#distance`: the norm of an ablation's single aux label


@dataclass(frozen=True)
class AuxNormSettings:
    """How much simulation the estimate uses."""

    num_problems: int = 20
    states_per_problem: int = 50  # per controller
    params_per_state: int = 4
    num_pairs: int = 20_000
    max_samples_total: int = 2_000

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if not isinstance(value, int) or isinstance(value, bool) or value <= 0:
                raise ValueError(f"aux_norm.{name} must be a positive integer, got {value!r}")


def domain_set_key(domain: Domain) -> str:
    """Name of the set of domains the estimate covers (a suite lists its members)."""
    members = getattr(domain, "member_names", None)
    return "+".join(sorted(members)) if members else domain.name


def config_key(domain: Domain, domain_config: dict[str, Any]) -> str:
    """Cache key of a domain: its name(s) and a hash of its resolved config."""
    digest = hashlib.sha256(json.dumps(domain_config, sort_keys=True).encode()).hexdigest()
    return f"{domain_set_key(domain)}-{digest[:10]}"


def estimate_aux_norm(
    domain: Domain, seed: int, settings: AuxNormSettings = AuxNormSettings()
) -> dict[str, np.ndarray]:
    """n_d per controller key: RMS of z_i - z_j over random pairs of (state, uniform params).

    States come from planning with the base sampler (uniform, or hand-crafted where the
    domain has one), so they are the states each controller is really called in.
    """
    rng = np.random.default_rng([seed, 7])
    per_step = min(100, settings.max_samples_total)
    planner = SeSamEPlanner(
        domain,
        PlannerConfig(max_samples_total=settings.max_samples_total, max_samples_per_step=per_step),
    )
    sampler = make_base_sampler(domain)
    distance_of = getattr(domain, "aux_distance", None)
    signals: dict[str, list[np.ndarray]] = {}
    distances: dict[str, list[float]] = {}
    features: dict[str, list[np.ndarray]] = {}
    for index in range(settings.num_problems):
        task = domain.sample_task(np.random.default_rng([seed, 7, index]))
        result = planner.solve(task, sampler, np.random.default_rng([seed, 8, index]))
        by_controller: dict[str, list[int]] = {}
        for i, attempt in enumerate(result.attempts):
            if attempt.ground_op.controller.dim == 0:
                continue  # abstract-only operators have no parameters to learn
            by_controller.setdefault(generic_key(domain, attempt.ground_op), []).append(i)
        # Stratified per controller, so late-skeleton controllers (Place) get states too.
        for indices in by_controller.values():
            size = min(settings.states_per_problem, len(indices))
            for i in sorted(rng.choice(indices, size=size, replace=False)):
                state, op = result.attempts[i].state, result.attempts[i].ground_op
                controller = op.controller
                for _ in range(settings.params_per_state):
                    params = rng.uniform(controller.low_array, controller.high_array)
                    z = domain.aux_signals(state, op, params)
                    key = generic_key(domain, op)
                    signals.setdefault(key, []).append(z)
                    features.setdefault(key, []).append(domain.features(state, op.objects))
                    if distance_of is not None:
                        distances.setdefault(key, []).append(distance_of(state, op, params))
    norms = {}
    for name, rows in sorted(signals.items()):
        z = np.stack(rows)
        i = rng.integers(0, len(z), settings.num_pairs)
        j = rng.integers(0, len(z), settings.num_pairs)
        norms[name] = np.maximum(np.sqrt(np.mean((z[i] - z[j]) ** 2, axis=0)), MIN_NORM)
    # The ablations' single labels: mean |d_i - d_j| and mean ||x_i - x_j|| over random pairs
    # (their own generator, so the geometric norms above stay as they were).
    pairs = np.random.default_rng([seed, 9])
    for name, rows in sorted(features.items()):
        x = np.stack(rows)
        i, j = pairs.integers(0, len(x), (2, settings.num_pairs))
        spread = np.mean(np.linalg.norm(x[i] - x[j], axis=1))
        norms[f"{name}{ABLATION_SEPARATOR}reconstruction"] = np.array([max(spread, MIN_NORM)])
        if name in distances:
            d = np.asarray(distances[name])
            d = d[np.isfinite(d)]
            if len(d):
                i, j = pairs.integers(0, len(d), (2, settings.num_pairs))
                spread = np.mean(np.abs(d[i] - d[j]))
                norms[f"{name}{ABLATION_SEPARATOR}distance"] = np.array([max(spread, MIN_NORM)])
    return norms


def cache_path(
    cache_dir: str | Path, domain_key: str, seed: int, settings: AuxNormSettings
) -> Path:
    """Where the estimate for (resolved domain config, seed, settings) is cached."""
    tag = (
        f"v{ESTIMATOR_VERSION}-p{settings.num_problems}s{settings.states_per_problem}"
        f"q{settings.params_per_state}n{settings.num_pairs}b{settings.max_samples_total}"
    )
    return Path(cache_dir) / f"aux_norm-{domain_key}-seed{seed}-{tag}.json"


def load_or_estimate(
    domain: Domain,
    seed: int,
    cache_dir: str | Path,
    settings: AuxNormSettings,
    domain_key: str,
) -> tuple[dict[str, np.ndarray], Path, bool]:
    """(norms, cache file, whether it came from the cache)."""
    path = cache_path(cache_dir, domain_key, seed, settings)
    if path.exists():
        try:
            data = json.loads(path.read_text())
            return {k: np.asarray(v, dtype=float) for k, v in data["norms"].items()}, path, True
        except (OSError, ValueError, KeyError) as exc:
            log.warning("ignoring unreadable aux-norm cache %s (%s); re-estimating", path, exc)
    norms = estimate_aux_norm(domain, seed, settings)
    write_json_atomic(
        path,
        {
            "domain_set": domain_set_key(domain),
            "domain_key": domain_key,
            "seed": seed,
            "settings": settings.__dict__,
            "norms": {k: v.tolist() for k, v in norms.items()},
        },
    )
    return norms, path, False


def format_norms(norms: dict[str, np.ndarray]) -> str:
    """One line for logs."""
    return "; ".join(f"{k}: {np.round(v, 3).tolist()}" for k, v in norms.items())
