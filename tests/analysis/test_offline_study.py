"""The offline-study aggregator on hand-made run outputs: exact means and standard errors."""

import json
import math

import pytest

from tamp_ll.analysis import offline_study, stats


def write(folder, k, seed, samplers, num_problems=10):
    """A summary.json as an offline job leaves it; each domain has `num_problems` tests."""
    folder.mkdir(parents=True)
    summary = {
        "experiment": "offline",
        "domain": "suite_2d",
        "num_train_problems": k,
        "seed": seed,
        "samplers": {
            name: {
                "domains": {
                    domain: {
                        "mean_samples_per_attempted": s,
                        "solve_rate": r,
                        "mean_samples_per_solved": p,
                        "num_problems": num_problems,
                        "num_solved": round(r * num_problems),
                    }
                    for domain, (s, r, p) in domains.items()
                }
            }
            for name, domains in samplers.items()
        },
    }
    (folder / "summary.json").write_text(json.dumps(summary))


def test_domain_average_per_trial_then_spread_across_trials(tmp_path):
    # Trial 0: books 1000 / 90%, cups 3000 / 70% -> 2000 / 80; trial 1: 4000 / 60 everywhere.
    write(
        tmp_path / "0", 50, 0, {"mixture": {"books": (1000, 0.9, 800), "cups": (3000, 0.7, 2000)}}
    )
    write(tmp_path / "1", 50, 1, {"mixture": {"books": (4000, 0.6, 900), "cups": (4000, 0.6, 900)}})
    write(tmp_path / "2", 200, 0, {"uniform": {"books": (500, 1.0, 500), "cups": (700, 1.0, 700)}})
    table = offline_study.read_study(tmp_path)
    cell = table["mixture"][50]
    assert cell.trials == 2
    assert cell.samples == pytest.approx(3000.0)
    assert cell.samples_se == pytest.approx(math.sqrt(2 * 1000**2) / math.sqrt(2))  # std 1414
    assert cell.solved == pytest.approx(70.0) and cell.solved_se == pytest.approx(10.0)
    assert cell.per_solved == pytest.approx((1400 + 900) / 2)
    assert table["uniform"][200].samples == 600.0 and table["uniform"][200].samples_se == 0.0
    assert list(table) == ["uniform", "mixture"]
    text = offline_study.markdown(table)
    assert "| mixture | 3,000 ± 1,000 / 70.0 ± 10.0 | 1,904 / 94.3 | - | - |" in text
    offline_study.main([str(tmp_path)])
    assert (tmp_path / "table.md").exists() and (tmp_path / "samples_vs_K.png").exists()


def test_ratio_and_per_domain_tables_from_hand_made_trials(tmp_path):
    # K=50: uniform books 2000 / cups 4000 (3000), mixture 1000 / 2000 (1500): 0.50x.
    write(
        tmp_path / "0",
        50,
        0,
        {
            "uniform": {"books": (2000, 0.8, 900), "cups": (4000, 0.6, 1000)},
            "mixture": {"books": (1000, 0.9, 800), "cups": (2000, 0.9, 700)},
            "mixture@competence": {"books": (900, 0.9, 800), "cups": (2100, 0.9, 700)},
        },
    )
    table = offline_study.read_study(tmp_path)
    ratios = offline_study.ratio_markdown(table)
    assert "| uniform | 1.00x (70%) | 1.00x (93%) |" in ratios
    assert "| mixture | 0.50x (90%) | 0.62x (94%) |" in ratios  # the paper: 1,904 / 3,064
    assert "| mixture@competence | 0.50x (90%) | - |" in ratios  # no paper row
    domains = offline_study.domain_markdown(table)
    assert "| sampler | books | cups |" in domains
    assert "| mixture@competence | 900 | 2,100 |" in domains


def test_ratio_divides_by_uniform_on_the_same_trials_only(tmp_path):
    # Uniform on seeds 0 and 1 (4000, 2000); nsrt on seed 0 only (6000): 1.50x, not 6000/3000.
    write(tmp_path / "0", 50, 0, {"uniform": {"books": (4000, 0.5, 900)},
                                  "nsrt": {"books": (6000, 0.2, 900)}})  # fmt: skip
    write(tmp_path / "1", 50, 1, {"uniform": {"books": (2000, 0.9, 900)}})
    write(tmp_path / "2", 50, 2, {"generic": {"books": (1000, 0.9, 900)}})
    table = offline_study.read_study(tmp_path)
    assert table["uniform"][50].by_seed == ((0, 4000.0), (1, 2000.0))
    ratios = offline_study.ratio_markdown(table)
    assert "| nsrt | 1.50x (20%) | 2.77x (23%) |" in ratios
    assert "| generic | - | 0.83x (90%) |" in ratios  # no trial in common with uniform


def test_matched_ratio_uses_the_seeds_both_have():
    assert stats.matched_ratio({0: 6000.0}, {0: 4000.0, 1: 2000.0}) == 1.5
    assert stats.matched_ratio({0: 1.0, 2: 3.0}, {2: 2.0}) == 1.5
    assert stats.matched_ratio({2: 1.0}, {0: 4000.0}) is None
    assert stats.matched_ratio({0: 1.0}, {0: 0.0}) is None


def test_a_weighting_variant_is_dashed_in_its_base_samplers_colour() -> None:
    mixture_color, mixture_style = offline_study.line_style("mixture")
    assert mixture_style == "-" and mixture_color is not None
    assert offline_study.line_style("mixture@competence") == (mixture_color, "--")
    assert offline_study.line_style("cd_mixture@competence")[0] != mixture_color


def test_failure_tables_sum_the_trials_and_pool_the_solved_samples(tmp_path):
    # books: trial 0 9 of 10 solved at 800 each, trial 1 6 of 10 at 900 -> 5/20 failed and
    # (9 * 800 + 6 * 900) / 15 = 840 per solved; cups trial 0 solves none of its 10.
    write(
        tmp_path / "0", 50, 0, {"mixture": {"books": (1000, 0.9, 800), "cups": (10000, 0.0, None)}}
    )
    write(tmp_path / "1", 50, 1, {"mixture": {"books": (4000, 0.6, 900), "cups": (4000, 0.6, 900)}})
    text = offline_study.failure_markdown(offline_study.read_study(tmp_path))
    failed, per_solved = text.split("Per domain, samples per solved problem")
    assert "| mixture | 5/20 | 14/20 |" in failed
    assert "| mixture | 840 | 900 |" in per_solved  # cups: trial 1's 6 solves only
