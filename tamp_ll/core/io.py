"""Atomic file writes (readers never see half a file; a crash keeps the old one), and the
closing line that names where a run's outputs went."""

from __future__ import annotations

import gzip
import json
import os
import tempfile
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


# mkstemp creates files readable by the owner only; finished files get the usual mode.
FILE_MODE = 0o666 & ~_umask()


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path next to `path`; on success rename it over `path`."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, FILE_MODE)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_json_atomic(path: str | Path, data: Any) -> None:
    """Write JSON atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")


def outputs_line(folder: str | Path, names: Iterable[str]) -> str:
    """`outputs in <folder>: a, b`: a run's closing line, naming its main files that exist.

    A name with `*` stands for the files it matches, shown with their count.
    """
    folder = Path(folder)
    shown = []
    for name in names:
        if "*" in name:
            count = len(list(folder.glob(name)))
            shown += [f"{name} ({count})"] if count else []
        elif (folder / name).exists():
            shown.append(name)
    return f"outputs in {folder}: {', '.join(shown) or 'none'}"


def json_lines(text: str, source: str | Path) -> list[tuple[int, dict[str, Any]]]:
    """(line number, object) of every non-empty line of a JSON-lines text; a ValueError
    naming `source` and the line where one is not a JSON object (a killed run's torn line)."""
    out = []
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError as exc:
            raise ValueError(
                f"{source} line {number} is not valid JSON ({exc.msg} at column {exc.colno})"
            ) from exc
        if not isinstance(record, dict):
            raise ValueError(f"{source} line {number} is not a JSON object")
        out.append((number, record))
    return out


def gzipped_or_plain(path: Path) -> Path:
    """The file, or its `<name>.gz` copy where only that exists (a collected job folder)."""
    packed = path.with_name(path.name + ".gz")
    return packed if not path.exists() and packed.exists() else path


def read_maybe_gzipped(path: Path) -> str:
    """The text of `gzipped_or_plain(path)` (OSError, EOFError or UnicodeDecodeError when
    it is missing or unreadable)."""
    source = gzipped_or_plain(path)
    data = source.read_bytes()
    return (gzip.decompress(data) if source.suffix == ".gz" else data).decode()
