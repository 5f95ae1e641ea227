"""The names and colours of the methods the analysis compares, in one place."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

# The base samplers a learned method is measured against (lifelong: planar / household).
BASELINES = ("uniform", "handcrafted")
# One colour per sampler method, in every figure.
SAMPLER_COLORS = {
    "uniform": "tab:gray",
    "handcrafted": "tab:gray",
    "nsrt": "tab:brown",
    "specialized": "tab:blue",
    "generic": "tab:orange",
    "mixture": "tab:green",
    "cd_generic": "tab:red",
    "cd_mixture": "tab:purple",
}
# Lifelong methods are `<sampler>+<strategy>`; the mixture's strategies get their own shades.
METHOD_COLORS = {
    "mixture+finetune": "tab:olive",
    "mixture+retrain": "tab:cyan",
    "mixture+replay [per-domain models]": "black",
}
OTHER_COLOR = "tab:pink"  # a method with no colour of its own (bar charts need one)


def method_color(method: str) -> str | None:
    """The colour of a sampler (`mixture`) or lifelong method (`mixture+replay`); None: unknown."""
    return METHOD_COLORS.get(method) or SAMPLER_COLORS.get(method.partition("+")[0])


DEFAULT_FEATURES = "operator"  # the paper's feature group: labels carry no suffix for it


def features_label(features: Any) -> str:
    """A `features` config node (or its group name) as a label: the group, with its settings
    in brackets where any are set (`scene`, `scene[neighbors=0]`, `scene[summary=occupancy]`)."""
    if not isinstance(features, Mapping):
        return str(features or DEFAULT_FEATURES)
    name = str(features.get("name", DEFAULT_FEATURES))
    settings = sorted((k, v) for k, v in features.items() if k != "name")
    if not settings:
        return name
    return name + "[" + ",".join(f"{k}={v}" for k, v in settings) + "]"


def features_suffix(group: str) -> str:
    """What a method's label gains under another feature group: `mixture+replay [scene]`."""
    return "" if group == DEFAULT_FEATURES else f" [{group}]"
