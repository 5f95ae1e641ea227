"""The one entry point: `python -m tamp_ll.run experiment=<name> [overrides]`."""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.utils import get_method
from omegaconf import DictConfig

from tamp_ll.experiments.common import ConfigError

CONF_DIR = Path(__file__).resolve().parent / "conf"
_GROUP_OVERRIDE = re.compile(r"^\+?(?P<group>[a-z_]+)=(?P<value>.+)$")


def unknown_group_choice(argv: list[str], conf_dir: Path = CONF_DIR) -> str | None:
    """One-line message if an override names a config-group option that does not exist."""
    for arg in argv:
        match = _GROUP_OVERRIDE.match(arg)
        if match is None or not (conf_dir / match["group"]).is_dir():
            continue
        group = match["group"]
        value = match["value"]
        if value.startswith(("choice(", "range(", "glob(")):
            continue  # Hydra sweep functions: Hydra checks those itself
        for choice in value.split(","):
            if choice == "null" or (conf_dir / group / f"{choice}.yaml").exists():
                continue
            options = sorted(p.stem for p in (conf_dir / group).glob("*.yaml"))
            return f"unknown {group} '{choice}' (choose from: {', '.join(options)})"
    return None


@hydra.main(version_base="1.3", config_path="conf", config_name="config")
def _hydra_main(cfg: DictConfig) -> float | None:
    run_dir = Path(HydraConfig.get().runtime.output_dir)
    try:
        runner = get_method(cfg.runner)
        summary = runner(cfg, run_dir)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
    # Returning a scalar lets Hydra sweepers optimize it.
    value = summary.get("solve_rate") if isinstance(summary, dict) else None
    return float(value) if isinstance(value, int | float) else None


def main() -> None:
    """Check group choices, keep wandb offline by default, then hand over to Hydra."""
    message = unknown_group_choice(sys.argv[1:])
    if message is not None:
        print(f"error: {message}", file=sys.stderr)
        sys.exit(2)
    os.environ.setdefault("WANDB_MODE", "offline")
    _hydra_main()


if __name__ == "__main__":
    main()
