"""Aux normalization estimated by simulation, and its on-disk cache."""

import math

import numpy as np
import pytest

from tamp_ll.learning.aux_norm import (
    AuxNormSettings,
    config_key,
    estimate_aux_norm,
    load_or_estimate,
)
from tests.helpers.toy_domain import ToyDomain

SETTINGS = AuxNormSettings(
    num_problems=4,
    states_per_problem=20,
    params_per_state=10,
    num_pairs=40_000,
    max_samples_total=200,
)


def test_rms_pair_difference_of_uniform_params():
    # The toy aux signal is the param itself, uniform on [0, 1]: E[(u - u')^2] = 1/6.
    norms = estimate_aux_norm(ToyDomain(2), seed=0, settings=SETTINGS)
    assert sorted(norms) == ["Fill", "Fill#reconstruction"]  # the toy domain has no distance
    assert norms["Fill"].shape == (1,)
    assert abs(norms["Fill"][0] - math.sqrt(1 / 6)) < 0.01


def test_estimate_is_cached_per_domain_config_and_seed(tmp_path):
    domain = ToyDomain(2)
    key = config_key(domain, {"num_slots": 2})
    first, path, cached = load_or_estimate(domain, 0, tmp_path, SETTINGS, key)
    assert not cached and path.exists() and "toy" in path.name and "seed0" in path.name
    second, _, cached_again = load_or_estimate(domain, 0, tmp_path, SETTINGS, key)
    assert cached_again
    np.testing.assert_array_equal(first["Fill"], second["Fill"])
    _, other_seed, _ = load_or_estimate(domain, 1, tmp_path, SETTINGS, key)
    assert other_seed != path
    # Another domain setting (e.g. more clutter) is another cache entry: no stale reuse.
    other_key = config_key(domain, {"num_slots": 2, "num_obstacles": 3})
    _, other_config, hit = load_or_estimate(domain, 0, tmp_path, SETTINGS, other_key)
    assert other_config != path and not hit


def test_impossible_settings_are_refused():
    with pytest.raises(ValueError, match="aux_norm.num_pairs"):
        AuxNormSettings(num_pairs=0)
