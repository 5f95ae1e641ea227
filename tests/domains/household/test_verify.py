"""`experiment=verify` on hand-made household plans: re-execution and drift."""

import math

import numpy as np
import pytest

from tamp_ll.domains.household.catalog import CAN, POS
from tamp_ll.domains.household.world import HouseholdDomain
from tamp_ll.experiments.verify import atom_strings, verify_plan

from .helpers import resting, robot_at, state_of
from .test_probes import (
    FOOD_SIZE,
    FRIDGE_SIZE,
    OPS,
    fridge_scene,
    holding,
    level_params,
)

DRIFT_SECONDS = 1.0  # long enough for a can 10 cm up to land (0.14 s)
CAN_SIZE = (0.066, 0.066, 0.12)


@pytest.fixture(scope="module")
def domain():
    return HouseholdDomain(settle_steps=240)


def entry_of(domain, state, steps) -> dict:
    """A plans.jsonl entry: the initial state and (operator, objects, params) per step, with
    the atoms that the domain's own step gives."""
    init = [[o.name, o.type.name, [float(v) for v in state[o]]] for o in state.objects]
    by_name = {o.name: o for o in state.objects}
    stored = []
    for name, objects, params in steps:
        op = OPS[name].ground(tuple(by_name[n] for n in objects))
        state = domain.step(state, op, np.asarray(params, dtype=float))
        assert state is not None, domain.last_failure
        stored.append(
            {"operator": name, "objects": list(objects), "params": list(params),
             "atoms": atom_strings(domain, state)}
        )  # fmt: skip
    return {"index": 0, "domain": "household", "init": init, "steps": stored}


def fridge_plan(domain):
    state = state_of(*fridge_scene(1.0), robot=robot_at(FRIDGE_SIZE[0] / 2 + 0.45, 0.0, math.pi))
    food = next(o for o in state.objects if o.name == "food0")
    held = holding(state, food, math.pi, (0.0, 0.0, FOOD_SIZE[2] / 2 + 0.031))
    params = [float(v) for v in level_params()[1]]
    return entry_of(domain, held, [("PlaceInside", ("food0", "fridge"), params)])


def test_a_good_plan_reexecutes_and_stays_put(domain):
    result = verify_plan(domain, fridge_plan(domain), DRIFT_SECONDS)
    assert result["reexecuted"] and result["failed_step"] is None
    assert result["max_drift_m"] < 0.001


def test_a_plan_with_other_atoms_does_not_reexecute(domain):
    entry = fridge_plan(domain)
    entry["steps"][0]["atoms"] = entry["steps"][0]["atoms"][1:]
    result = verify_plan(domain, entry, DRIFT_SECONDS)
    assert not result["reexecuted"] and result["failed_step"] == 0


@pytest.mark.parametrize("height", [0.05, 0.1])
def test_a_plan_that_leaves_an_object_floating_reports_its_drift(domain, height):
    can = resting(CAN, "can0", (1.0, 1.0), CAN_SIZE, base_z=height)
    table = fridge_scene(0.0)[0]
    state = state_of(table, can, robot=robot_at(1.0, -0.8, 0.0))
    entry = entry_of(domain, state, [("NavigateTo", ("fridge",), [0.8, -0.6])])
    result = verify_plan(domain, entry, DRIFT_SECONDS)
    assert result["reexecuted"]  # NavigateTo simulates nothing: the can stays in the air
    assert result["max_drift_m"] == pytest.approx(height, abs=0.003)
    assert state[can[0]][POS][2] == pytest.approx(height + CAN_SIZE[2] / 2)


def test_the_experiment_writes_one_entry_per_stored_plan(domain, tmp_path):
    import json

    from omegaconf import OmegaConf

    from tamp_ll.config.loading import ConfigError, load_option
    from tamp_ll.experiments import verify
    from tamp_ll.experiments.common import RunContext

    solved = tmp_path / "solved"
    solved.mkdir()
    node = OmegaConf.to_container(load_option("domain", "household/putting_leftovers_away"))
    (solved / "run.json").write_text(json.dumps({"config": {"domain": node}}))
    cfg = OmegaConf.create({"verify": {"run_dir": str(solved), "drift_seconds": DRIFT_SECONDS}})
    with pytest.raises(ConfigError, match="plans.jsonl"):
        verify.validate(cfg)
    plans = [fridge_plan(domain), {**fridge_plan(domain), "index": 7}]
    plans[1]["steps"][0]["params"][0] += 1.0  # released a metre in front of the fridge
    (solved / "plans.jsonl").write_text("".join(json.dumps(p) + "\n" for p in plans))
    verify.validate(cfg)
    out = tmp_path / "verify"
    out.mkdir()
    verify.run(cfg, RunContext(out, "test", 0))
    report = json.loads((out / "verify.json").read_text())
    assert [(p["index"], p["reexecuted"]) for p in report["plans"]] == [(0, True), (7, False)]
    assert report["plans"][0]["max_drift_m"] < 0.001
    assert report["drift"] == "simulated" and report["num_reexecuted"] == 1
    assert report["plans"][1]["failed_step"] == 0
    assert "| household | 2 | 50% |" in (out / "verify.md").read_text()
