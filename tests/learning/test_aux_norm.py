"""Aux normalization estimated by simulation, and its on-disk cache."""

import math

import numpy as np

from tamp_ll.learning.aux_norm import AuxNormSettings, estimate_aux_norm, load_or_estimate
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
    assert list(norms) == ["Fill"]
    assert norms["Fill"].shape == (1,)
    assert abs(norms["Fill"][0] - math.sqrt(1 / 6)) < 0.01


def test_estimate_is_cached_per_domain_set_and_seed(tmp_path):
    domain = ToyDomain(2)
    first, path, cached = load_or_estimate(domain, 0, tmp_path, SETTINGS)
    assert not cached and path.exists() and "toy" in path.name and "seed0" in path.name
    second, _, cached_again = load_or_estimate(domain, 0, tmp_path, SETTINGS)
    assert cached_again
    np.testing.assert_array_equal(first["Fill"], second["Fill"])
    _, other_path, _ = load_or_estimate(domain, 1, tmp_path, SETTINGS)
    assert other_path != path
