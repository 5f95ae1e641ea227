"""wandb's modes and their checks, shared by the experiments' logger and the aggregators."""

from __future__ import annotations

import netrc
import os

WANDB_MODES = ("offline", "online", "disabled")


class LoggerConfigError(ValueError):
    """A logger setting that cannot work."""


def check_wandb_mode(mode: str) -> None:
    """A clear error for an unknown mode, or for online without credentials."""
    if mode not in WANDB_MODES:
        raise LoggerConfigError(
            f"unknown logger.mode '{mode}' (choose from: {', '.join(WANDB_MODES)})"
        )
    if mode == "online" and not _has_wandb_key():
        raise LoggerConfigError(
            "logger.mode=online needs a wandb API key (set WANDB_API_KEY or run `wandb login`)"
        )


def _has_wandb_key() -> bool:
    if os.environ.get("WANDB_API_KEY"):
        return True
    try:
        hosts = netrc.netrc().hosts
    except (FileNotFoundError, netrc.NetrcParseError, OSError):
        return False
    return any("wandb" in host for host in hosts)
