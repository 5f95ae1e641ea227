"""The analysis tools' bad-input contract: one line `error: <message>` on stderr, exit 2.

As for `python -m tamp_ll.run` (experiments/launch.py), a refused command writes nothing:
every input and output path is checked before the first file is written.
"""

from __future__ import annotations

import argparse
import html
import os
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import NoReturn

from tamp_ll.core.wandb_mode import check_wandb_mode

EXIT_BAD_INPUT = 2


class BadInput(ValueError):
    """A command's input refused before anything is written (one line, exit 2)."""


def one_line(message: str) -> str:
    """A message on one line (argparse's and some exceptions' span several)."""
    return " ".join(str(message).split())


def refuse(message: str) -> NoReturn:
    """Say `error: <message>` on one stderr line and exit 2."""
    print(f"error: {one_line(message)}", file=sys.stderr)
    sys.exit(EXIT_BAD_INPUT)


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line and exit 2 (`--help` unchanged).

    Subparsers are made of the parser's own class, so theirs are one line too.
    """

    def error(self, message: str) -> NoReturn:
        """One line instead of argparse's usage plus `prog: error: ...`."""
        refuse(message)


def check_dirs(paths: Sequence[Path]) -> None:
    """Every path is an existing directory (BadInput naming those that are not)."""
    missing = [str(p) for p in paths if not p.is_dir()]
    if missing:
        raise BadInput(f"no such directory: {', '.join(missing)}")


# The files that make a folder one run's directory (written by every experiment).
JOB_FILES = ("run.json", "summary.json")


@dataclass(frozen=True)
class OutDir:
    """An output directory that passed `check_out_dir`; `create` makes it if it is new."""

    path: Path
    exists: bool

    def create(self) -> Path:
        """The directory, made now if it is new (its parent exists: checked)."""
        if not self.exists:
            self.path.mkdir(exist_ok=True)
        return self.path


def writable(path: Path) -> bool:
    """Whether new files can be made in a directory (os.access: mode bits, read-only mounts)."""
    return os.access(path, os.W_OK | os.X_OK)


def check_out_dir(path: Path, files: Sequence[str] = (), flag: str = "--out") -> OutDir:
    """An existing writable directory, or a new one whose parent is (made only by `create`).

    `files` are the names to be written into it: none may be an existing directory. A missing
    parent is refused rather than made, so that a mistyped path leaves no tree of folders.
    """
    if path.exists():
        if not path.is_dir():
            raise BadInput(f"{flag} {path} is a file, not a directory")
        if not writable(path):
            raise BadInput(f"{flag} {path} is not writable")
        if is_run_dir(path):  # a run directory holds one run: no aggregate goes into it
            raise BadInput(f"{flag} {path} is a run's directory: choose a folder of its own")
        taken = [name for name in files if (path / name).is_dir()]
        if taken:
            raise BadInput(f"{flag} {path}: {', '.join(taken)} is a directory, not a file")
        return OutDir(path, exists=True)
    if path.is_symlink():
        raise BadInput(f"{flag} {path} is a broken symbolic link")
    parent = path.absolute().parent
    if not parent.is_dir():
        what = "is a file" if parent.exists() else "does not exist"
        raise BadInput(f"{flag} {path}: its parent {parent} {what}")
    if not writable(parent):
        raise BadInput(f"{flag} {path} cannot be created: {parent} is not writable")
    return OutDir(path, exists=False)


def is_run_dir(path: Path) -> bool:
    """Whether a folder is one run's directory (it holds a JOB_FILES file)."""
    return any((path / name).is_file() for name in JOB_FILES)


def aggregate_out(out: Path | None, first: Path, files: Sequence[str]) -> OutDir | None:
    """Where an aggregator writes: `--out`, else its first DIR, but never into one run's
    directory (None: the first DIR is one, so only stdout gets the tables)."""
    if out is not None:
        return check_out_dir(out, files)
    return None if is_run_dir(first) else check_out_dir(first, files)


def skipped_line(first: Path, files: Sequence[str]) -> str:
    """The note of an aggregator that wrote nothing because its first DIR is a run's."""
    names = ", ".join(files)
    return f"note: {names} not written: {first} is a run's directory (--out DIR keeps them)"


WANDB_FOLDER = "wandb"  # what `--wandb` adds to an aggregator's output folder


def add_wandb_flag(parser: argparse.ArgumentParser) -> None:
    """`--wandb`: also log the aggregate's figures and tables to an offline wandb run."""
    parser.add_argument(
        "--wandb",
        action="store_true",
        help=f"also log the figures (as images) and tables to a wandb run under OUT/{WANDB_FOLDER}"
        " (offline unless WANDB_MODE says otherwise)",
    )


def wandb_mode() -> str:
    """The mode `--wandb` runs in: WANDB_MODE, else offline (LoggerConfigError if unusable)."""
    mode = os.environ.get("WANDB_MODE", "offline")
    check_wandb_mode(mode)
    return mode


def outputs_with_wandb(files: Sequence[str], wandb: bool) -> tuple[str, ...]:
    """An aggregator's outputs, and `WANDB_FOLDER` under `--wandb`, whose WANDB_MODE is
    checked here, before anything is written (LoggerConfigError)."""
    if not wandb:
        return tuple(files)
    wandb_mode()
    return (*files, WANDB_FOLDER)


def log_aggregate_to_wandb(
    folder: Path, figures: Sequence[str], tables: Sequence[str], name: str
) -> None:
    """One wandb run (group `aggregate`) in `folder/wandb` holding each figure as an image
    under `figures/<stem>` and each markdown table's text under `tables/<stem>`."""
    os.environ.setdefault("WANDB_SILENT", "true")
    import wandb

    run = wandb.init(
        project="tamp_ll", dir=str(folder), mode=wandb_mode(), name=name, group="aggregate"
    )
    row: dict[str, object] = {
        f"figures/{Path(figure).stem}": wandb.Image(str(folder / figure)) for figure in figures
    }
    for table in tables:
        text = html.escape((folder / table).read_text())
        row[f"tables/{Path(table).stem}"] = wandb.Html(f"<pre>{text}</pre>", inject=False)
    run.log(row)
    run.finish()
