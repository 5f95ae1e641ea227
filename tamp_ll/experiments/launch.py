"""From the command line to a run: compose, validate, claim the run directory, then run.

Before Hydra writes anything, `preflight` composes the config of every job the command
line asks for (a multirun sweep is expanded), validates every setting, and claims the run
(or sweep) directory. A bad input therefore ends with one line on stderr and exit code 2,
and leaves nothing behind; an existing run's files are never touched.
"""

from __future__ import annotations

import errno
import importlib
import itertools
import logging
import os
import re
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any, NoReturn

import hydra
from omegaconf import DictConfig, OmegaConf

from tamp_ll.config.loading import CONFIG_MODULE, CONFIG_NAME, ConfigError, hydra_error_line
from tamp_ll.config.run_id import reset_process_run_id
from tamp_ll.core import interrupts
from tamp_ll.experiments.common import RunContext, RunInterrupted
from tamp_ll.experiments.rundir import (
    RunClaim,
    RunDirError,
    claim,
    prepare_dir,
    read_status,
)

log = logging.getLogger(__name__)
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130
# Hydra flags that only print information: hand them to Hydra untouched.
INFO_FLAGS = {
    "--help",
    "-h",
    "--hydra-help",
    "--cfg",
    "-c",
    "--info",
    "-i",
    "--shell-completion",
    "-sc",
    "--version",
}
MULTIRUN_FLAGS = {"--multirun", "-m"}
VALUE_FLAGS = {
    "--config-name",
    "-cn",
    "--config-dir",
    "-cd",
    "--config-path",
    "-cp",
    "--package",
    "-p",
    "--experimental-rerun",
}


@dataclass
class CommandLine:
    """The parts of a `python -m tamp_ll.run` command line that preflight needs."""

    overrides: list[str]
    multirun: bool = False
    info_only: bool = False
    config_name: str = CONFIG_NAME
    config_dirs: list[str] = field(default_factory=list)


def parse_command_line(argv: Sequence[str]) -> CommandLine:
    """Split Hydra's flags from the overrides."""
    line = CommandLine(overrides=[])
    args = list(argv)
    i = 0
    while i < len(args):
        arg = args[i]
        name, _, inline = arg.partition("=") if arg.startswith("--") else (arg, "", "")
        if name in INFO_FLAGS or arg in INFO_FLAGS:
            line.info_only = True
        elif arg in MULTIRUN_FLAGS:
            line.multirun = True
        elif name in VALUE_FLAGS:
            value = inline or (args[i + 1] if i + 1 < len(args) else "")
            i += 0 if inline else 1
            if name in ("--config-name", "-cn"):
                line.config_name = value
            elif name in ("--config-dir", "-cd"):
                line.config_dirs.append(str(Path(value).resolve()))
        else:
            line.overrides.append(arg)
        i += 1
    if any(o.startswith("hydra.mode=") and o.endswith("MULTIRUN") for o in line.overrides):
        line.multirun = True
    return line


# ----- composing ------------------------------------------------------------------------
@dataclass(frozen=True)
class ComposedJob:
    """One job's resolved config and where Hydra would write it."""

    cfg: DictConfig  # the job config, resolved, without Hydra's node
    run_dir: Path
    sweep_dir: Path
    experiment: str
    sweeper_params: dict[str, str]  # hydra.sweeper.params (sweeps a config defines)
    launcher: dict[str, Any] = field(default_factory=dict)  # hydra.launcher (a multirun's)


def compose_job(line: CommandLine, overrides: Sequence[str]) -> ComposedJob:
    """Compose and resolve one job's config; bad input raises ConfigError."""
    from hydra import compose, initialize_config_module
    from hydra.core.global_hydra import GlobalHydra
    from hydra.core.hydra_config import HydraConfig

    from tamp_ll.config.schema import register_schemas

    register_schemas()
    extra = list(overrides)
    if line.config_dirs:
        extra.append(f"hydra.searchpath=[{','.join('file://' + d for d in line.config_dirs)}]")
    GlobalHydra.instance().clear()
    try:
        with initialize_config_module(CONFIG_MODULE, version_base="1.3"):
            cfg = compose(line.config_name, overrides=extra, return_hydra_config=True)
            HydraConfig.instance().set_config(cfg)
            keys = [k for k in cfg if k != "hydra"]
            job = OmegaConf.to_container(OmegaConf.masked_copy(cfg, keys), resolve=True)
            run_dir = str(OmegaConf.select(cfg, "hydra.run.dir") or "")
            sweep_dir = str(OmegaConf.select(cfg, "hydra.sweep.dir") or "")
            experiment = str(cfg.hydra.runtime.choices.get("experiment"))
            params = OmegaConf.select(cfg, "hydra.sweeper.params") or {}
            sweeper_params = {str(k): str(v) for k, v in params.items()}
            launcher = OmegaConf.to_container(cfg.hydra.launcher, resolve=True)
    except ConfigError:
        raise
    except Exception as exc:  # Hydra and OmegaConf raise many types
        raise ConfigError(hydra_error_line(exc)) from exc
    finally:
        GlobalHydra.instance().clear()
    key, value = ("hydra.sweep.dir", sweep_dir) if line.multirun else ("hydra.run.dir", run_dir)
    if not value.strip():
        # Path("") is the current directory: the run would be written where the shell is.
        raise ConfigError(f"{key} is empty: name a directory (or leave it out for the default)")
    return ComposedJob(
        OmegaConf.create(job),
        Path(run_dir),
        Path(sweep_dir),
        experiment,
        sweeper_params,
        launcher if isinstance(launcher, dict) else {},
    )


def sweep_jobs(line: CommandLine) -> list[list[str]]:
    """The override list of every job of a multirun, in Hydra's order.

    Sweeps a config defines (`hydra.sweeper.params`, e.g. `study=small`) come first and the
    command line's overrides after them, as Hydra's basic sweeper does.
    """
    from hydra.core.override_parser.overrides_parser import OverridesParser

    parser = OverridesParser.create()
    try:
        parsed = parser.parse_overrides(list(line.overrides))
    except Exception as exc:
        raise ConfigError(hydra_error_line(exc)) from exc
    fixed = [o.input_line for o in parsed if not o.is_sweep_override()]
    params = compose_job(line, fixed).sweeper_params
    given = {o.get_key_element() for o in parsed}
    from_config = [f"{k}={v}" for k, v in params.items() if k not in given]
    try:
        everything = parser.parse_overrides(from_config + list(line.overrides))
        return sweep_product(everything)
    except ConfigError:
        raise
    except Exception as exc:
        raise ConfigError(hydra_error_line(exc)) from exc


def sweep_product(overrides: Sequence[Any]) -> list[list[str]]:
    """The jobs of parsed overrides, as Hydra's basic sweeper orders them (public API only).

    A key given twice keeps its first position and its last value; the jobs are the
    cartesian product of every key's values, the last key varying fastest.
    """
    values: dict[str, list[str]] = {}
    for override in overrides:
        key = override.get_key_element()
        if not override.is_sweep_override():
            values[key] = [f"{key}={override.get_value_element_as_str()}"]
        elif override.is_discrete_sweep():
            values[key] = [f"{key}={v}" for v in override.sweep_string_iterator()]
        else:
            raise ConfigError(f"'{override.input_line}': range and interval sweeps need a sweeper")
    return [list(job) for job in itertools.product(*values.values())]


def check_launcher(launcher: dict[str, Any]) -> None:
    """Settings a launcher would only refuse after the sweep started (joblib's n_jobs=0)."""
    if str(launcher.get("_target_", "")).endswith("JoblibLauncher"):
        n_jobs = launcher.get("n_jobs")
        if isinstance(n_jobs, bool) or not isinstance(n_jobs, int) or n_jobs == 0:
            raise ConfigError(
                f"hydra.launcher.n_jobs must be a non-zero integer (-1: every core), got {n_jobs}"
            )


# ----- validating -------------------------------------------------------------------------
def experiment_module(cfg: DictConfig) -> ModuleType:
    """The module named by `runner` (it has `validate(cfg)` and `run(cfg, ctx)`)."""
    try:
        return importlib.import_module(str(cfg.runner))
    except ImportError as exc:
        raise ConfigError(f"unknown runner '{cfg.runner}': {exc}") from exc


def validate_job(cfg: DictConfig, overrides: Sequence[str] = ()) -> ModuleType:
    """Every check an experiment makes before it writes anything (of its config, and of
    the overrides it would ignore: `check_overrides`, where the experiment has one)."""
    from tamp_ll.experiments.common import validate_common

    validate_common(cfg)
    module = experiment_module(cfg)
    check_overrides = getattr(module, "check_overrides", None)
    if check_overrides is not None:
        check_overrides(list(overrides))
    module.validate(cfg)
    if bool(cfg.resume) and not getattr(module, "RESUMABLE", False):
        name = module.__name__.rsplit(".", 1)[-1]
        raise ConfigError(f"resume=true: experiment {name} cannot resume")
    return module


def job_config(cfg: DictConfig) -> dict[str, Any]:
    """The resolved job config without Hydra's node (what run.json records)."""
    return {k: v for k, v in OmegaConf.to_container(cfg, resolve=True).items() if k != "hydra"}


def missing_dirs(path: Path) -> list[Path]:
    """The directory and those of its ancestors that do not exist yet, deepest first."""
    return [p for p in [path, *path.absolute().parents] if not p.exists()]


def remove_empty(created: list[Path]) -> None:
    """Undo the directories a refused claim made (a too-long last name leaves its parents)."""
    for folder in created:
        try:
            folder.rmdir()
        except OSError as exc:
            if exc.errno not in (errno.ENOENT, errno.ENAMETOOLONG):
                return  # not empty: someone else's now


@dataclass
class Preflight:
    """What preflight found and holds: the run (or sweep) directory claimed for this command."""

    argv: list[str]
    claim: RunClaim | None = None
    sweep_dir: Path | None = None


_PREFLIGHT: Preflight | None = None


def preflight(line: CommandLine) -> Preflight:
    """Compose and validate every job, then claim the run or sweep directory."""
    if not line.multirun:
        job = compose_job(line, line.overrides)
        module = validate_job(job.cfg, line.overrides)
        created = missing_dirs(job.run_dir)
        check = getattr(module, "check_resume", None)
        try:
            held = claim(
                job.run_dir,
                job_config(job.cfg),
                job.experiment,
                int(job.cfg.seed),
                list(line.overrides),
                resume=bool(job.cfg.resume),
                resumable=getattr(module, "RESUMABLE", False),
                before_resume=None if check is None else lambda: check(job.cfg, job.run_dir),
            )
        except RunDirError as exc:
            remove_empty(created)
            raise ConfigError(str(exc)) from exc
        run_dir_override = f"hydra.run.dir={quote_override_value(str(job.run_dir))}"
        return Preflight([*line.overrides, run_dir_override], claim=held)
    sweep_dir: Path | None = None
    for overrides in sweep_jobs(line):
        job = compose_job(line, overrides)
        check_launcher(job.launcher)
        validate_job(job.cfg, overrides)
        if bool(job.cfg.resume):
            raise ConfigError("resume=true works for single runs, not for a multirun sweep")
        sweep_dir = sweep_dir or job.sweep_dir
    assert sweep_dir is not None
    created = missing_dirs(sweep_dir)
    try:
        prepare_dir(sweep_dir)
    except RunDirError as exc:
        remove_empty(created)
        raise ConfigError(str(exc)) from exc
    if any(sweep_dir.iterdir()):
        raise ConfigError(
            f"sweep dir {sweep_dir} is not empty: it holds an earlier sweep; choose another "
            "hydra.sweep.dir"
        )
    sweep_override = f"hydra.sweep.dir={quote_override_value(str(sweep_dir))}"
    return Preflight([*line.overrides, sweep_override], sweep_dir=sweep_dir)


# ----- running ------------------------------------------------------------------------------
def exit_interrupted(message: str) -> NoReturn:
    """Say `message` on stderr and end with exit code 130, skipping interpreter teardown.

    Every file of the run is written and closed by now. Skipping teardown keeps native
    libraries from running their finalizers in whatever order the collector finds their
    objects after an interrupt (an interrupted planar run once ended in SIGABRT there).
    """
    print(message, file=sys.stderr)
    sys.stdout.flush()
    sys.stderr.flush()
    logging.shutdown()
    os._exit(EXIT_INTERRUPTED)


def run_job(cfg: DictConfig) -> Any:
    """Hydra's task function: run one job in its claimed directory, recording its status."""
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    hydra_cfg = HydraConfig.get()
    run_dir = Path(hydra_cfg.runtime.output_dir)
    multirun = hydra_cfg.mode == RunMode.MULTIRUN
    module = experiment_module(cfg)
    if multirun:
        reset_process_run_id()
        held = claim(
            run_dir,
            job_config(cfg),
            str(hydra_cfg.runtime.choices.get("experiment")),
            int(cfg.seed),
            list(hydra_cfg.overrides.task),
            hydra_files=(hydra_cfg.output_subdir or ".hydra", f"{hydra_cfg.job.name}.log"),
        )
    else:
        assert _PREFLIGHT is not None and _PREFLIGHT.claim is not None
        held = _PREFLIGHT.claim
    options = hydra_cfg.runtime.choices.items()
    choices = {str(k): str(v) for k, v in options if not str(k).startswith("hydra")}
    ctx = RunContext(run_dir, held.run_id, int(cfg.seed), bool(cfg.resume), choices)
    interrupts.install_signal_handlers()  # a multirun job's own process (joblib) too
    interrupted: str | None = None
    try:
        interrupts.check()  # a signal during Hydra's start-up
        summary = module.run(cfg, ctx)
        # A signal the run's last safe point did not see (writing its outputs) still lands:
        # every file is complete, and a resume rewrites the outputs.
        interrupts.check()
    except RunInterrupted as exc:
        held.set_status("interrupted", message=str(exc))
        if multirun:
            raise KeyboardInterrupt(str(exc)) from exc
        interrupted = str(exc)
    except KeyboardInterrupt:
        interrupted = f"interrupted; results so far in {run_dir}"
        held.set_status("interrupted", message=interrupted)
        if multirun:
            raise
    except (ValueError, OSError) as exc:
        # Configuration problems found at run time, corrupt files, a full disk: one line
        # on stderr; the traceback goes to the run's log.
        message = _failure_line(exc, run_dir)
        _log_traceback(run_dir / f"{hydra_cfg.job.name}.log")
        held.set_status("failed", message=message)
        if multirun:
            return None
        print(f"error: {message}", file=sys.stderr)
        sys.exit(1)
    except Exception as exc:
        held.set_status("failed", message=f"{type(exc).__name__}: {exc}")
        if multirun:
            log.exception("job failed")
            return None
        raise
    finally:
        held.release()
    if interrupted is not None:
        exit_interrupted(interrupted)
    held.set_status("finished", finished=time.strftime("%Y-%m-%dT%H:%M:%S"))
    value = summary.get("solve_rate") if isinstance(summary, dict) else None
    return float(value) if isinstance(value, int | float) else None


def _log_traceback(path: Path) -> None:
    """The current exception's traceback into the run's log file (not the console)."""
    import traceback

    try:
        with path.open("a") as f:
            traceback.print_exc(file=f)
    except OSError:
        pass  # a full disk: the one-line message is all we can give


def _failure_line(exc: BaseException, run_dir: Path) -> str:
    if isinstance(exc, OSError) and exc.errno == 28:
        return f"disk full while writing {exc.filename or run_dir}"
    if isinstance(exc, OSError):
        return f"cannot write {exc.filename or run_dir}: {exc.strerror}"
    return str(exc)


@hydra.main(version_base="1.3", config_path="../conf", config_name=CONFIG_NAME)
def hydra_entry(cfg: DictConfig) -> float | None:
    """Hydra's task function (after `main` has validated and claimed the run dir)."""
    return run_job(cfg)


def sweep_report(sweep_dir: Path) -> tuple[int, list[str]]:
    """(number of jobs, one line per job that did not finish) of a finished sweep."""
    jobs = sorted(p for p in sweep_dir.iterdir() if p.is_dir() and (p / "run.json").exists())
    bad = []
    for job in jobs:
        status = read_status(job) or {}
        if status.get("status") != "finished":
            bad.append(f"{job.name}: {status.get('status')} ({status.get('message', '')})")
    return len(jobs), bad


_PLAIN_VALUE = re.compile(r"[\w/.\-+:~]*", re.ASCII)  # Hydra's grammar: ASCII unquoted


def quote_override_value(value: str) -> str:
    """A value as Hydra's override grammar reads it back verbatim (paths with `=` or `,`)."""
    if _PLAIN_VALUE.fullmatch(value):
        return value
    return "'" + value.replace("'", "\\'") + "'"  # backslashes stay: only quotes are escaped


def _release_unstarted() -> None:
    """A claimed run that never started: record it as interrupted (nothing else written)."""
    held = _PREFLIGHT.claim if _PREFLIGHT is not None else None
    if held is not None and held.lock_fd >= 0:
        held.set_status("interrupted", message="interrupted before the run started")
        held.release()


def main(argv: Sequence[str] | None = None) -> None:
    """`python -m tamp_ll.run`: preflight, then Hydra."""
    global _PREFLIGHT
    # Before anything is written: a signal from here on ends with a message and exit 130.
    interrupts.install_signal_handlers()
    argv = list(sys.argv[1:] if argv is None else argv)
    os.environ.setdefault("WANDB_MODE", "offline")
    from tamp_ll.config.help import register_help_resolvers
    from tamp_ll.config.schema import register_schemas

    try:  # a signal in these seconds (config classes built, the command line parsed) too
        register_schemas()
        register_help_resolvers()  # read by --help's template (conf/config.yaml)
        line = parse_command_line(argv)
    except KeyboardInterrupt:
        exit_interrupted("interrupted before the run started")
    if not line.info_only:
        try:
            _PREFLIGHT = preflight(line)
            interrupts.check()  # one dropped in a native callback during validation
        except ConfigError as exc:
            print(f"error: {exc}", file=sys.stderr)
            sys.exit(EXIT_BAD_INPUT)
        except KeyboardInterrupt:
            _release_unstarted()
            exit_interrupted("interrupted before the run started")
        flags = [a for a in argv if a not in line.overrides]
        sys.argv = [sys.argv[0], *flags, *_PREFLIGHT.argv]
    try:
        hydra_entry()
    except KeyboardInterrupt:  # in Hydra's own start-up, before the job's task function
        _release_unstarted()
        exit_interrupted("interrupted before the run started")
    if _PREFLIGHT is not None and _PREFLIGHT.sweep_dir is not None:
        total, bad = sweep_report(_PREFLIGHT.sweep_dir)
        if bad:
            print(f"multirun: {len(bad)} of {total} jobs did not finish:", file=sys.stderr)
            for line_ in bad:
                print(f"  {line_}", file=sys.stderr)
            sys.exit(1)
