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


def dotted_get(config: Mapping[str, Any], key: str) -> Any:
    """`config[a][b]` for `a.b`, None where any part is missing."""
    value: Any = config
    for part in key.split("."):
        if not isinstance(value, Mapping) or part not in value:
            return None
        value = value[part]
    return value


# Fit settings that change a method's result, and what its label gains away from the paper's
# value (a job without the key ran at the paper's): `mixture [bf16-mixed] K=50`.
# The text is a format string of the value, or the text of each value.
LABELLED_SETTINGS: dict[str, tuple[Any, str | dict[Any, str]]] = {
    "trainer.precision": ("32-true", "{}"),
    "model.holdout_fraction": (0.0, "holdout {}"),
    "model.early_stopping_patience": (None, "early stopping {}"),
    # `auto`: on under features=scene, off under operator (each group's own default)
    "sampler.proposal_precheck": ("auto", {True: "pre-check", False: "no pre-check"}),
    "sampler.base_share": (0.0, "base share {}"),
    "strategy.replay_weighting": ("parts", "replay by {}"),
}


def settings_suffix(config: Mapping[str, Any] | None) -> str:
    """What a label gains for each LABELLED_SETTINGS key away from the paper's value."""
    parts = []
    for key, (paper, text) in LABELLED_SETTINGS.items():
        value = dotted_get(config or {}, key)
        if value is not None and value != paper:
            parts.append(text[value] if isinstance(text, dict) else text.format(value))
    return f" [{', '.join(parts)}]" if parts else ""
