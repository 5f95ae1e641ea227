"""Loading config options by name, instantiating them, and one-line config errors."""

from __future__ import annotations

import inspect
import re
import types
import typing
from collections.abc import Mapping, Sequence
from typing import Any

from omegaconf import DictConfig, OmegaConf

from tamp_ll.core.interfaces import Domain
from tamp_ll.core.keys import MODEL_SCOPE_KEY, namespaced
from tamp_ll.domains.registry import household_domain_options

CONFIG_NAME = "config"
FEATURES_GROUP = "features"  # conf/features/: the sampler feature group of a run
CONFIG_MODULE = "tamp_ll.conf"


class ConfigError(ValueError):
    """A configuration value that cannot work; reported as one line, exit code 2."""


def hydra_error_line(exc: BaseException) -> str:
    """One line for an error Hydra or OmegaConf raised while composing."""
    from hydra.errors import MissingConfigException

    if isinstance(exc, MissingConfigException) and exc.missing_cfg_file and exc.options:
        group, _, choice = exc.missing_cfg_file.rpartition("/")
        options = sorted(exc.options)
        if group.split("/")[0] == "domain":
            # The household families are `domain` options one folder down.
            group, choice = "domain", exc.missing_cfg_file.removeprefix("domain/")
            options += household_domain_options()
        return f"unknown {group} '{choice}' (choose from: {', '.join(options)})"
    cause = exc.__cause__ or exc.__context__
    text = str(exc)
    typed = _typed_override_line(f"{text} {cause if cause is not None else ''}")
    if typed:
        return typed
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


_KINDS = {"Integer": "an integer", "Float": "a number", "Boolean": "true or false"}
_OVERRIDE = re.compile(r"Error merging override ([^=\s]+)=(\S*)")
_CONVERSION = re.compile(r"could not be converted to (Integer|Float|Boolean)|(is not a valid bool)")


def _typed_override_line(text: str) -> str | None:
    """`seed must be an integer, got inf` for OmegaConf's conversion errors of an override."""
    override, conversion = _OVERRIDE.search(text), _CONVERSION.search(text)
    if override is None or conversion is None:
        return None
    kind = _KINDS["Boolean" if conversion.group(2) else conversion.group(1)]
    return f"{override.group(1)} must be {kind}, got {override.group(2) or 'nothing'}"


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
        # A domain loaded by name computes the run's features (its config reads them).
        features = hydra_cfg.runtime.choices.get(FEATURES_GROUP)
        if features and group != FEATURES_GROUP:
            overrides.append(f"{FEATURES_GROUP}={features}")
    try:
        if GlobalHydra.instance().is_initialized():
            cfg = compose(config_name, overrides=overrides)
        else:
            with initialize_config_module(CONFIG_MODULE, version_base="1.3"):
                cfg = compose(config_name, overrides=overrides)
    except Exception as exc:  # Hydra raises many types
        raise ConfigError(hydra_error_line(exc)) from exc
    node = OmegaConf.select(cfg, group.split("/")[0])
    return OmegaConf.create(OmegaConf.to_container(node, resolve=True))


def load_domain(name: str, **overrides: Any) -> Domain:
    """A domain built from its config (`conf/domain/<name>.yaml`), with keys overridden."""
    node = load_option("domain", name)
    for key, value in overrides.items():
        node[key] = value
    return build_domain(node)


TRUE_WORDS = ("true", "yes", "on", "y", "1")  # what OmegaConf reads as a bool
FALSE_WORDS = ("false", "no", "off", "n", "0")


def _type_hints(target: Any) -> dict[str, Any]:
    """The constructor's (or function's) parameter types; {} where they cannot be read."""
    try:
        return typing.get_type_hints(target.__init__ if inspect.isclass(target) else target)
    except Exception:  # unresolvable hints only mean "not checked"
        return {}


def _group_options(path: str) -> list[str]:
    """The options of a config group named like a key (`sampler.weighting`), if it is one."""
    from importlib.resources import files

    folder = files(CONFIG_MODULE).joinpath(*path.split("."))
    if not folder.is_dir():
        return []
    return sorted(f.name[:-5] for f in folder.iterdir() if f.name.endswith(".yaml"))


def _typed_value(value: Any, hint: Any, path: str) -> Any:
    """A setting checked against its declared type (bool-ish words read as OmegaConf does)."""
    args = typing.get_args(hint)
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        kinds = [a for a in args if a is not type(None)]
        if len(kinds) == 1:
            return _typed_value(value, kinds[0], path)
        if int in kinds and isinstance(value, str) and re.fullmatch(r"[+-]?\d+", value.strip()):
            return int(value)  # a quoted integer where a word is also allowed (`25`, `auto`)
        return value
    if hint is bool:
        if isinstance(value, bool):
            return value
        word = str(value).lower() if isinstance(value, str | int) else None
        if word in TRUE_WORDS or word in FALSE_WORDS:
            return word in TRUE_WORDS
        raise ConfigError(f"{path} must be true or false, got {value!r}")
    if hint is int:
        if isinstance(value, str) and re.fullmatch(r"[+-]?\d+", value.strip()):
            return int(value)  # a quoted integer, as the schema's IntegerNode reads it
        if isinstance(value, int) and not isinstance(value, bool):
            return value
        raise ConfigError(f"{path} must be an integer, got {value!r}")
    if hint is float:
        if isinstance(value, str):
            try:
                return float(value)
            except ValueError:
                pass
        elif isinstance(value, int | float) and not isinstance(value, bool):
            return value
        raise ConfigError(f"{path} must be a number, got {value!r}")
    if hint is str:
        if isinstance(value, int | float) and not isinstance(value, bool):
            return str(value)  # checkpoint=123 names a file "123", as a StringNode reads it
        if isinstance(value, str):
            return value
        raise ConfigError(f"{path} must be a string, got {value!r}")
    origin = typing.get_origin(hint) or hint
    if origin in (list, tuple, Sequence):
        if isinstance(value, list | tuple):
            return value  # the constructor checks the items, with its own words
        raise ConfigError(f"{path} must be a list, got {value!r}")
    if origin in (dict, Mapping) and isinstance(value, dict) and len(args) == 2:
        return {k: _typed_value(v, args[1], f"{path}.{k}") for k, v in value.items()}
    if inspect.isclass(origin) and origin.__module__.startswith("tamp_ll."):
        if isinstance(value, dict) and "_target_" in value:
            return typed_node(value, path)
        options = _group_options(path)
        choose = f" (choose one with {path.replace('.', '/')}=<name>: {', '.join(options)})"
        raise ConfigError(
            f"{path} must be a config node with a _target_, got {value!r}"
            + (choose if options else "")
        )
    return value


def typed_node(node: Any, path: str) -> dict[str, Any]:
    """A `_target_` node with every setting checked against the constructor's type hints.

    Sampler, domain, strategy and logger nodes have no schema (each option has its own
    keys), so their constructor's annotations are their types: `'false'` reads as false,
    `maybe` for a bool, `5` for a list or `bogus` for a weighting node are refused here.
    """
    from hydra.utils import get_object

    plain = OmegaConf.to_container(node, resolve=True) if isinstance(node, DictConfig) else node
    if not isinstance(plain, dict) or "_target_" not in plain:
        return plain
    try:
        target = get_object(str(plain["_target_"]))
    except Exception:  # instantiate reports an unknown target
        return dict(plain)
    hints = _type_hints(target)
    typed = dict(plain)
    for key, value in plain.items():
        if not str(key).startswith("_") and key in hints:
            typed[key] = _typed_value(value, hints[key], f"{path}.{key}")
    return typed


def instantiate(node: Any, what: str, **kwargs: Any) -> Any:
    """`hydra.utils.instantiate` of a typed node (`typed_node`), errors as one ConfigError."""
    from hydra.errors import InstantiationException
    from hydra.utils import instantiate as hydra_instantiate

    node = typed_node(node, what)
    try:
        return hydra_instantiate(node, **kwargs)
    except InstantiationException as exc:
        cause = exc.__cause__ if exc.__cause__ is not None else exc
        message = " ".join(str(cause).split())
        raise ConfigError(f"bad {what} config: {message}") from exc
    except (ValueError, TypeError) as exc:
        raise ConfigError(f"bad {what} config: {' '.join(str(exc).split())}") from exc


def build_domain(cfg: DictConfig | dict[str, Any]) -> Domain:
    """Instantiate a domain node (`cfg.domain`, or a node itself).

    Given a run's whole config, the domain must compute the run's `features` group: a
    domain without that feature set is a ConfigError.
    """
    group, scope = None, None
    if isinstance(cfg, DictConfig) and "domain" in cfg:
        domain = instantiate(cfg.domain, "domain")
        group = OmegaConf.select(cfg, f"{FEATURES_GROUP}.name")
    else:
        node = dict(cfg) if isinstance(cfg, dict) else OmegaConf.to_container(cfg)
        scope = node.pop(MODEL_SCOPE_KEY, None)
        domain = instantiate(node, "domain")
    if scope is not None:  # this domain's models are its own (lifelong.model_scope=domain)
        domain.model_scope = str(scope)
        domain.sampler_namespace = namespaced(domain.sampler_namespace, str(scope))
    # A group's settings may follow its name (`scene[k=8,r=2]`).
    if group is not None and group != domain.feature_group.split("[", 1)[0]:
        raise ConfigError(
            f"features={group} is not implemented for domain {domain.name} yet "
            f"(it has features={domain.feature_group})"
        )
    return domain
