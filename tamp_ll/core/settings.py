"""Building frozen settings dataclasses from config mappings."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields
from typing import Any, TypeVar

SettingsT = TypeVar("SettingsT")


def settings_from(cls: type[SettingsT], values: Mapping[str, Any], section: str) -> SettingsT:
    """`cls(**values)`, naming any key the dataclass does not have (e.g. `model.hidden_size`)."""
    known = {f.name for f in fields(cls)}  # type: ignore[arg-type]
    unknown = sorted(set(values) - known)
    if unknown:
        names = ", ".join(f"{section}.{k}" for k in unknown)
        raise ValueError(f"unknown setting(s): {names}")
    return cls(**values)
