"""Transition data per sampler key, saved to and loaded from compact npz files."""

from __future__ import annotations

import json
import zipfile
import zlib
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np

from tamp_ll.core.io import atomic_path
from tamp_ll.learning.records import TransitionRecord

FIELDS = ("x", "phi", "z", "valid", "success", "partial", "domain", "problem", "distance")
# Boolean filters of `select`: stored flags, plus derived ones.
FILTERS = ("all", "valid", "success", "partial", "positive", "failed")
INDEX_VERSION = 3


class DatasetError(ValueError):
    """A dataset file that is missing, corrupt or inconsistent."""


class TransitionDataset:
    """Records grouped by specialized key; generic views pool keys with the same controller."""

    def __init__(self) -> None:
        self._merged: dict[str, dict[str, np.ndarray]] = {}
        # Appended arrays wait here until a query needs them: appending one problem at a
        # time must not copy everything recorded so far.
        self._pending: dict[str, list[dict[str, np.ndarray]]] = {}
        self.controller_of: dict[str, str] = {}
        self.feature_names: dict[str, tuple[str, ...]] = {}  # per controller key

    # ----- building -------------------------------------------------------------------
    def add(self, records: Iterable[TransitionRecord]) -> None:
        """Append records."""
        grouped: dict[str, list[TransitionRecord]] = {}
        for r in records:
            grouped.setdefault(r.operator_key, []).append(r)
        for key, group in grouped.items():
            controller = group[0].controller
            self._claim(key, controller, group[0].feature_names)
            new = {
                "x": np.stack([r.x for r in group]).astype(float),
                "phi": np.stack([r.phi for r in group]).astype(float).reshape(len(group), -1),
                "z": np.stack([r.z for r in group]).astype(float),
                "valid": np.array([r.valid for r in group], dtype=bool),
                "success": np.array([r.success for r in group], dtype=bool),
                "partial": np.array([r.partial for r in group], dtype=bool),
                "domain": np.array([r.domain for r in group], dtype=str),
                "problem": np.array([r.problem for r in group], dtype=np.int64),
                "distance": np.array([r.distance for r in group], dtype=float),
            }
            self._merge(key, new)

    def _claim(self, key: str, controller: str, names: tuple[str, ...]) -> None:
        """Record key -> controller and the controller's feature schema; conflicts are errors."""
        if self.controller_of.setdefault(key, controller) != controller:
            raise DatasetError(f"{key} recorded under two controllers")
        if not names:
            return
        known = self.feature_names.setdefault(controller, tuple(names))
        if known != tuple(names):
            raise DatasetError(
                f"controller {controller}: features of {key} are {len(names)} wide "
                f"({', '.join(names[:3])}, ...), but earlier data of this controller has "
                f"{len(known)} ({', '.join(known[:3])}, ...); generic models cannot pool them"
            )

    def _merge(self, key: str, new: dict[str, np.ndarray]) -> None:
        first = self._merged.get(key) or next(iter(self._pending.get(key, [])), None)
        if first is not None:
            for name in ("x", "phi", "z"):
                if first[name].shape[1] != new[name].shape[1]:
                    raise DatasetError(
                        f"{key}: {name} has {new[name].shape[1]} columns, "
                        f"not {first[name].shape[1]}"
                    )
        self._pending.setdefault(key, []).append(new)

    @property
    def _data(self) -> dict[str, dict[str, np.ndarray]]:
        """Every key's arrays, with pending appends concatenated (once)."""
        for key, parts in self._pending.items():
            old = self._merged.get(key)
            chunks = ([old] if old is not None else []) + parts
            self._merged[key] = (
                chunks[0]
                if len(chunks) == 1
                else {f: np.concatenate([c[f] for c in chunks]) for f in FIELDS}
            )
        self._pending.clear()
        return self._merged

    def extend(self, other: TransitionDataset) -> None:
        """Append another dataset's records."""
        for key, arrays in other._data.items():
            controller = other.controller_of[key]
            self._claim(key, controller, other.feature_names.get(controller, ()))
            self._merge(key, arrays)

    # ----- queries --------------------------------------------------------------------
    @property
    def keys(self) -> list[str]:
        """Specialized keys present, sorted."""
        return sorted(self._data)

    @property
    def controllers(self) -> list[str]:
        """Controllers present (the generic keys), sorted."""
        return sorted(set(self.controller_of.values()))

    def keys_of(self, controller: str) -> list[str]:
        """Specialized keys recorded under a controller."""
        return [k for k in self.keys if self.controller_of[k] == controller]

    def select(self, key: str, field: str = "success") -> dict[str, np.ndarray]:
        """Arrays of one specialized key, filtered by one of FILTERS (`positive` = success or
        partial, `failed` = the invalid samples)."""
        arrays = self._data.get(key)
        if arrays is None:
            raise KeyError(key)
        return {f: v[self._mask(arrays, field)] for f, v in arrays.items()}

    def select_generic(self, controller: str, field: str = "success") -> dict[str, np.ndarray]:
        """Arrays of every key of a controller, pooled (the generic sampler's data)."""
        parts = [self.select(k, field) for k in self.keys_of(controller)]
        if not parts:
            raise KeyError(controller)
        return {f: np.concatenate([p[f] for p in parts]) for f in FIELDS}

    def row_ids(self, key: str, field: str = "success") -> np.ndarray:
        """Stable ids of the rows of `select(key, field)`, one (problem, key hash, rank among
        the problem's rows of the key) per row: they do not change as later problems arrive."""
        problems = self.select(key, field)["problem"]
        ids = np.empty((len(problems), 3), dtype=np.int64)
        ids[:, 0] = problems
        ids[:, 1] = zlib.crc32(key.encode())
        ids[:, 2] = _rank_within(problems)
        return ids

    def row_ids_generic(self, controller: str, field: str = "success") -> np.ndarray:
        """`row_ids` of the rows of `select_generic(controller, field)`, in its order."""
        parts = [self.row_ids(k, field) for k in self.keys_of(controller)]
        if not parts:
            raise KeyError(controller)
        return np.concatenate(parts)

    @staticmethod
    def _mask(arrays: dict[str, np.ndarray], field: str) -> np.ndarray:
        if field not in FILTERS:
            raise ValueError(f"unknown record filter '{field}' (choose from: {', '.join(FILTERS)})")
        if field == "all":
            return np.ones(len(arrays["valid"]), dtype=bool)
        if field == "failed":
            return ~arrays["valid"]
        if field == "positive":
            return arrays["success"] | arrays["partial"]
        return arrays[field]

    def count(self, key: str, field: str = "success") -> int:
        """Number of records of a key passing a filter (0 for unknown keys)."""
        arrays = self._data.get(key)
        return 0 if arrays is None else int(self._mask(arrays, field).sum())

    def counts(self) -> dict[str, dict[str, int]]:
        """Per key: record counts for every filter."""
        return {k: {f: self.count(k, f) for f in FILTERS} for k in self.keys}

    def filtered(self, field: str) -> TransitionDataset:
        """A dataset holding only the records that pass a filter."""
        out = TransitionDataset()
        out.controller_of = dict(self.controller_of)
        out.feature_names = dict(self.feature_names)
        for key, arrays in self._data.items():
            mask = self._mask(arrays, field)
            out._merged[key] = {f: v[mask] for f, v in arrays.items()}
        return out

    def problems_below(self, limit: int) -> TransitionDataset:
        """A dataset holding the records of problems with index < `limit`."""
        return self._subset(lambda arrays: arrays["problem"] < limit)

    def problems_in(self, first: int, end: int) -> TransitionDataset:
        """A dataset holding the records of problems with first <= index < end."""
        return self._subset(lambda arrays: (arrays["problem"] >= first) & (arrays["problem"] < end))

    def _subset(self, rows: Callable[[dict[str, np.ndarray]], np.ndarray]) -> TransitionDataset:
        out = TransitionDataset()
        out.feature_names = dict(self.feature_names)
        for key, arrays in self._data.items():
            mask = rows(arrays)
            if mask.any():
                out._merged[key] = {f: v[mask] for f, v in arrays.items()}
                out.controller_of[key] = self.controller_of[key]
                controller = self.controller_of[key]
                if controller in self.feature_names:
                    out.feature_names[controller] = self.feature_names[controller]
        return out

    def __len__(self) -> int:
        return sum(len(a["valid"]) for a in self._data.values())

    # ----- files ----------------------------------------------------------------------
    def to_arrays(self) -> dict[str, np.ndarray]:
        """Flat npz-ready arrays plus a JSON index."""
        index = {
            "keys": self.keys,
            "controller_of": self.controller_of,
            "feature_names": {k: list(v) for k, v in self.feature_names.items()},
            "version": INDEX_VERSION,
        }
        arrays = {"index": np.array(json.dumps(index))}
        for i, key in enumerate(self.keys):
            for f in FIELDS:
                arrays[f"k{i}_{f}"] = self._data[key][f]
        return arrays

    def save(self, path: str | Path) -> None:
        """Write atomically (temporary file, then rename)."""
        with atomic_path(path) as tmp, tmp.open("wb") as f:
            np.savez_compressed(f, **self.to_arrays())

    @classmethod
    def load(cls, path: str | Path) -> TransitionDataset:
        """Read a file written by `save`."""
        path = Path(path)
        if not path.exists():
            raise DatasetError(f"dataset file not found: {path}")
        try:
            with np.load(path, allow_pickle=False) as data:
                index = json.loads(str(data["index"]))
                if index.get("version") != INDEX_VERSION:
                    raise DatasetError(
                        f"dataset file {path} has format version {index.get('version')}, "
                        f"expected {INDEX_VERSION}"
                    )
                dataset = cls()
                for i, key in enumerate(index["keys"]):
                    dataset._merged[key] = {f: data[f"k{i}_{f}"] for f in FIELDS}
                    dataset.controller_of[key] = index["controller_of"][key]
                dataset.feature_names = {k: tuple(v) for k, v in index["feature_names"].items()}
        except DatasetError:
            raise
        except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
            first = (str(exc).splitlines() or [type(exc).__name__])[0]
            raise DatasetError(f"corrupt dataset file {path}: {first}") from exc
        return dataset


def _rank_within(groups: np.ndarray) -> np.ndarray:
    """Each row's position among the rows of its group (in the given order)."""
    order = np.argsort(groups, kind="stable")
    ordered = groups[order]
    starts = np.r_[0, np.flatnonzero(ordered[1:] != ordered[:-1]) + 1]
    sizes = np.diff(np.r_[starts, len(groups)])
    ranks = np.empty(len(groups), dtype=np.int64)
    ranks[order] = np.arange(len(groups)) - np.repeat(starts, sizes)
    return ranks


class TransitionStore:
    """A folder of dataset chunks: each append is one new file, written atomically."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)

    def chunks(self) -> list[Path]:
        """Chunk files in append order."""
        return sorted(self.root.glob("chunk-*.npz"))

    def append(self, records: Iterable[TransitionRecord] | TransitionDataset) -> Path:
        """Write the records as the next chunk; a crash leaves earlier chunks intact."""
        dataset = records if isinstance(records, TransitionDataset) else TransitionDataset()
        if not isinstance(records, TransitionDataset):
            dataset.add(records)
        existing = self.chunks()
        number = int(existing[-1].stem.split("-")[1]) + 1 if existing else 0
        path = self.root / f"chunk-{number:06d}.npz"
        dataset.save(path)
        return path

    def load(self) -> TransitionDataset:
        """All chunks merged."""
        merged = TransitionDataset()
        for path in self.chunks():
            merged.extend(TransitionDataset.load(path))
        return merged


class ProblemStore:
    """A folder with one dataset file per planned problem, named by its stream index.

    Written atomically one problem at a time; `truncate` removes what a resumed run is about
    to plan again, so the store always holds exactly the problems its owner has committed.
    """

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self.root.mkdir(parents=True, exist_ok=True)

    def path(self, index: int) -> Path:
        """The file of problem `index`."""
        return self.root / f"problem-{index:06d}.npz"

    def indices(self) -> list[int]:
        """Indices of the stored problems, in order."""
        return sorted(int(p.stem.split("-")[1]) for p in self.root.glob("problem-*.npz"))

    def write(self, index: int, records: Iterable[TransitionRecord]) -> None:
        """Store one problem's records (an empty file when it has none)."""
        dataset = TransitionDataset()
        dataset.add(records)
        dataset.save(self.path(index))

    def load(self, first: int, end: int) -> TransitionDataset:
        """Records of problems [first, end), merged in index order."""
        merged = TransitionDataset()
        for index in range(first, end):
            path = self.path(index)
            if not path.exists():
                raise DatasetError(f"problem store {self.root} misses problem {index}")
            merged.extend(TransitionDataset.load(path))
        return merged

    def truncate(self, end: int) -> None:
        """Delete every problem with index >= end."""
        for index in self.indices():
            if index >= end:
                self.path(index).unlink()
