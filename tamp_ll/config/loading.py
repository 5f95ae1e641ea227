"""Loading config options by name, instantiating them, and one-line config errors."""

from __future__ import annotations

from typing import Any

from omegaconf import DictConfig, OmegaConf

from tamp_ll.core.interfaces import Domain

CONFIG_NAME = "config"
CONFIG_MODULE = "tamp_ll.conf"


class ConfigError(ValueError):
    """A configuration value that cannot work; reported as one line, exit code 2."""


def hydra_error_line(exc: BaseException) -> str:
    """One line for an error Hydra or OmegaConf raised while composing."""
    from hydra.errors import MissingConfigException

    if isinstance(exc, MissingConfigException) and exc.missing_cfg_file and exc.options:
        group, _, choice = exc.missing_cfg_file.rpartition("/")
        return f"unknown {group} '{choice}' (choose from: {', '.join(sorted(exc.options))})"
    cause = exc.__cause__ or exc.__context__
    text = str(exc)
    if "Ambiguous value for argument" in text:
        argument = text.split("'")[1] if "'" in text else text
        return f"'{argument}' has a comma: add -m to sweep over it, or write a list as key=[a,b]"
    if "Could not override" in text or "Key '" in text and "not in" in text:
        key = text.split("'")[1] if "'" in text else text
        return f"unknown config key '{key}' (add a new key with +{key}=...)"
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    lines = [
        ln
        for ln in lines
        if not ln.startswith(("Set the environment", "object_type", "reference_type"))
    ]
    if cause is not None and not lines[1:]:
        extra = [ln.strip() for ln in str(cause).splitlines() if ln.strip()]
        lines += [ln for ln in extra if not ln.startswith(("object_type", "reference_type"))]
    return " ".join(lines).replace("    ", " ")


# ----- config options by name -------------------------------------------------------------
def load_option(group: str, name: str, extra: list[str] | None = None) -> DictConfig:
    """The config node of one option of a group (`sampler`, `domain`), by name.

    Composes the primary config with `<group>=<name>` (and `extra` overrides, such as a
    nested `sampler/weighting=...`), so options added through Hydra's search path
    (`hydra.searchpath=[...]`) resolve as they do on the command line.
    """
    from hydra import compose, initialize_config_module
    from hydra.core.global_hydra import GlobalHydra
    from hydra.core.hydra_config import HydraConfig

    from tamp_ll.config.schema import register_schemas

    register_schemas()
    overrides = [f"{group}={name}", *(extra or [])]
    config_name = CONFIG_NAME
    if HydraConfig.initialized():
        hydra_cfg = HydraConfig.get()
        if hydra_cfg.searchpath:
            overrides.append(f"hydra.searchpath=[{','.join(hydra_cfg.searchpath)}]")
        config_name = hydra_cfg.job.config_name or CONFIG_NAME
    try:
        if GlobalHydra.instance().is_initialized():
            cfg = compose(config_name, overrides=overrides)
        else:
            with initialize_config_module(CONFIG_MODULE, version_base="1.3"):
                cfg = compose(config_name, overrides=overrides)
    except Exception as exc:  # noqa: BLE001 - Hydra raises many types
        raise ConfigError(hydra_error_line(exc)) from exc
    node = OmegaConf.select(cfg, group.split("/")[0])
    return OmegaConf.create(OmegaConf.to_container(node, resolve=True))


def load_domain(name: str, **overrides: Any) -> Domain:
    """A domain built from its config (`conf/domain/<name>.yaml`), with keys overridden."""
    node = load_option("domain", name)
    for key, value in overrides.items():
        node[key] = value
    return build_domain(node)


def instantiate(node: Any, what: str, **kwargs: Any) -> Any:
    """`hydra.utils.instantiate`, with the constructor's complaint as one ConfigError line."""
    from hydra.errors import InstantiationException
    from hydra.utils import instantiate as hydra_instantiate

    try:
        return hydra_instantiate(node, **kwargs)
    except InstantiationException as exc:
        cause = exc.__cause__ if exc.__cause__ is not None else exc
        message = " ".join(str(cause).split())
        raise ConfigError(f"bad {what} config: {message}") from exc
    except (ValueError, TypeError) as exc:
        raise ConfigError(f"bad {what} config: {' '.join(str(exc).split())}") from exc


def build_domain(cfg: DictConfig | dict[str, Any]) -> Domain:
    """Instantiate a domain node (`cfg.domain`, or a node itself)."""
    node = cfg.domain if isinstance(cfg, DictConfig) and "domain" in cfg else cfg
    return instantiate(node, "domain")
