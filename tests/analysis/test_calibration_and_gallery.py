"""The calibration table from summary files, and the gallery of seeded problems."""

import json

import pytest
from PIL import Image

from tamp_ll.analysis import calibration, gallery


def write_summary(path, domain, rate, samples, seconds, micro=None):
    path.mkdir(parents=True)
    summary = {
        "domain": domain,
        "num_problems": 50,
        "solve_rate": rate,
        "mean_samples_per_solved": samples,
        "mean_time_per_problem_s": seconds,
        "us_per_simulated_sample": micro,
    }
    (path / "summary.json").write_text(json.dumps(summary))


def test_table_rows_in_planar_order_with_band_flags(tmp_path, capsys):
    write_summary(tmp_path / "1_domain=sticks", "sticks", 0.8, 3886.7, 0.61)
    write_summary(tmp_path / "0_domain=books", "books", 0.88, 1878.5, 0.24)
    write_summary(tmp_path / "2_domain=blocks", "blocks", 0.99, 120.0, 0.1)
    write_summary(tmp_path / "3_domain=none", "zeta", 0.0, None, 0.5)
    write_summary(tmp_path / "4_door", "locking_every_door", 0.52, 195.0, 0.25, 701.4)
    write_summary(tmp_path / "5_suitcase", "unpacking_suitcase", 1.0, 238.0, 0.33, 2129.0)
    calibration.main([str(tmp_path)])
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith("| domain |") and len(lines) == 9
    assert lines[8] == f"table of 6 runs under {tmp_path} (their summary.json); nothing written"
    assert lines[2] == "| books | 50 | 88% | 1,878 | 0.240 | - | yes |"
    assert lines[3] == "| sticks | 50 | 80% | 3,887 | 0.610 | - | yes |"
    assert lines[4] == "| blocks | 50 | 99% | 120 | 0.100 | - | no |"
    # Household families have their own band (50-95% solved with the hand-crafted sampler).
    assert lines[5] == "| locking_every_door | 50 | 52% | 195 | 0.250 | 701 | yes |"
    assert lines[6] == "| unpacking_suitcase | 50 | 100% | 238 | 0.330 | 2,129 | no |"
    assert lines[7] == "| zeta | 50 | 0% | - | 0.500 | - | - |"


def test_table_without_runs_exits_nonzero(tmp_path):
    with pytest.raises(SystemExit) as info:
        calibration.main([str(tmp_path)])
    assert info.value.code == 2


def test_gallery_renders_small_pngs(tmp_path):
    paths = gallery.render_gallery(tmp_path, seed=0, names=["cups", "lshape"], dpi=60)
    assert [p.name for p in paths] == ["cups.png", "lshape.png"]
    for path in paths:
        with Image.open(path) as image:
            assert image.size == (300, 300)
