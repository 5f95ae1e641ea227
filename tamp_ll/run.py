"""The one entry point: `python -m tamp_ll.run experiment=<name> [overrides]`."""

from __future__ import annotations

import hydra
from omegaconf import DictConfig, OmegaConf

from tamp_ll.experiments.rundir import process_run_id

# `${run_id:}` in hydra.run.dir / hydra.sweep.dir: a short random id, fixed per process.
if not OmegaConf.has_resolver("run_id"):
    OmegaConf.register_new_resolver("run_id", lambda: process_run_id())


@hydra.main(version_base="1.3", config_path="conf", config_name="config")
def hydra_entry(cfg: DictConfig) -> float | None:
    """Hydra's task function (after `launch.main` has validated and claimed the run dir)."""
    from tamp_ll.experiments.launch import run_job

    return run_job(cfg)


def main() -> None:
    """Validate everything, claim the run directory, then hand over to Hydra."""
    from tamp_ll.experiments.launch import main as launch_main

    launch_main()


if __name__ == "__main__":
    main()
