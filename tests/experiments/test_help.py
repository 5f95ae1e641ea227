"""`--help` describes the experiments and lists only the groups a user picks from."""

import subprocess
import sys
from importlib import resources
from pathlib import Path

from tamp_ll.config.help import HIDDEN_GROUPS, experiment_summary

REPO = Path(__file__).resolve().parents[2]


def test_an_experiment_summary_is_the_first_sentence_of_its_config_comment():
    assert experiment_summary("solve") == "Plan `num_problems` fresh problems with a fixed sampler."
    assert experiment_summary("visualize").startswith("Paper Figs. 2-3 on domain=push")
    assert experiment_summary("not_an_experiment") == ""


def test_help_lists_every_experiment_and_hides_internal_groups():
    proc = subprocess.run(
        [sys.executable, "-m", "tamp_ll.run", "--help"],
        cwd=REPO, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    text = proc.stdout
    experiments = text.split("== Experiments (experiment=<name>) ==\n")[1].split("\n\n")[0]
    folder = resources.files("tamp_ll.conf") / "experiment"
    names = sorted(
        p.name.removesuffix(".yaml") for p in folder.iterdir() if p.name.endswith(".yaml")
    )
    listed = [line.split()[0] for line in experiments.splitlines() if not line.startswith("   ")]
    assert listed == names
    assert f"  diagnose   {experiment_summary('diagnose')[:40]}" in experiments
    groups = text.split("== Configuration groups (group=option) ==\n")[1].split("\n\n")[0]
    group_names = {line.split(":")[0] for line in groups.splitlines() if not line.startswith(" ")}
    assert {
        "domain",
        "domain/household",
        "sampler",
        "sampler/weighting",
        "experiment",
    } <= group_names
    assert not group_names & set(HIDDEN_GROUPS)
