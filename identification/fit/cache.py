"""Cache of identification results, keyed by the container file's content and the settings.

An entry is the model JSON (``<key>.json``) plus the arrays the plots need (``<key>.npz``), both
written atomically; the JSON is written last, so an entry whose JSON exists is complete. The
directory is ``$SLOSHTRAY_CACHE_DIR`` or ``~/.cache/sloshtray``. An unreadable entry counts as a
miss (and is overwritten), an unwritable cache (read-only, a file, an entry that is a folder) is
warned about once: the cache only ever saves time, it never breaks a command.
"""

from __future__ import annotations

import hashlib
import json
import os
import warnings
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from sloshtray.errors import InputError
from sloshtray.files import atomic_output
from sloshtray.identification.model_json import read_model, write_model
from sloshtray.identification.pendulum_model import PendulumModel

# Bump when the identification changes what it computes, so old entries are not reused.
CACHE_VERSION = 7  # 7: graded 3-D meshes


def cache_directory() -> Path:
    """``$SLOSHTRAY_CACHE_DIR`` or ``~/.cache/sloshtray``."""
    configured = os.environ.get("SLOSHTRAY_CACHE_DIR")
    return Path(configured) if configured else Path.home() / ".cache" / "sloshtray"


def cache_key(content_hash: str, settings: dict[str, Any]) -> str:
    """A hex digest of the container content hash, the settings and the cache version."""
    record = {"version": CACHE_VERSION, "container": content_hash, "settings": settings}
    text = json.dumps(record, sort_keys=True, default=_plain)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _plain(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"cannot hash a setting of type {type(value).__name__}")


class IdentificationCache:
    """Models and plot arrays by key, in one directory."""

    def __init__(self, directory: str | os.PathLike[str] | None = None) -> None:
        self.directory = Path(directory) if directory is not None else cache_directory()

    def _paths(self, key: str) -> tuple[Path, Path]:
        return self.directory / f"{key}.json", self.directory / f"{key}.npz"

    def load(self, key: str) -> tuple[PendulumModel, dict[str, np.ndarray]] | None:
        """The cached model and arrays, or None when there is no complete, readable entry."""
        model_path, array_path = self._paths(key)
        try:
            if not model_path.is_file() or not array_path.is_file():
                return None
            model = read_model(model_path)
            with np.load(array_path) as arrays:
                return model, {name: arrays[name] for name in arrays.files}
        except (InputError, OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
            return None  # a damaged entry is a miss: it is computed and written again

    def store(self, key: str, model: PendulumModel, arrays: dict[str, np.ndarray]) -> None:
        """Write an entry atomically (arrays first, the model JSON last)."""
        model_path, array_path = self._paths(key)
        try:
            with atomic_output(array_path, "wb", now=True) as handle:
                np.savez(handle, **arrays)
            write_model(model, model_path, now=True)
        except (InputError, OSError) as exc:
            _warn_once(self.directory, exc)


_warned: set[Path] = set()


def _warn_once(directory: Path, problem: Exception) -> None:
    """Warn, once per cache folder and process, that the cache could not be written."""
    if directory in _warned:
        return
    _warned.add(directory)
    reason = problem.strerror if isinstance(problem, OSError) and problem.strerror else problem
    warnings.warn(
        f"the identification cache '{directory}' cannot be written ({reason}); the result is "
        "computed anyway but not cached (set SLOSHTRAY_CACHE_DIR to a writable folder).",
        UserWarning,
        stacklevel=3,
    )
