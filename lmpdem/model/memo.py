"""Derived arrays kept on disk under a hash of every input and of the code that makes them.

A run of a cached packing still found its pairs (scipy's k-d tree: three searches) and its
stability limit (an eigensolver) again, and imported scipy for them: most of a short run's
start-up beside `lmp` running the same deck.  They are pure functions of their inputs, so the
value kept under the hash is the value that would be computed, bit for bit (``np.save`` keeps
dtype and bytes).  The entries live beside the packing cache ($LMPDEM_CACHE, default
~/.cache/lmpdem, folder ``derived``); a missing, unreadable or foreign entry is computed again.
"""
from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path
from typing import Callable

import numpy as np


def cache_root() -> Path:
    """The folder of lmpdem's caches ($LMPDEM_CACHE, default ~/.cache/lmpdem)."""
    return Path(os.environ.get("LMPDEM_CACHE", Path.home() / ".cache" / "lmpdem"))


def _digest(kind: str, parts, sources) -> str:
    h = hashlib.sha256(kind.encode())
    for src in sources:   # the code that computes the value is part of its key
        h.update(Path(src).read_bytes())
    for p in parts:
        if p is None or isinstance(p, (str, int, float, bool)):
            h.update(f"|{type(p).__name__}:{p!r}".encode())
        else:
            a = np.ascontiguousarray(p)
            h.update(f"|{a.dtype.str}{a.shape}".encode())
            h.update(a.tobytes())
    return h.hexdigest()[:32]


def array(kind: str, parts: tuple, compute: Callable[[], np.ndarray], sources: tuple) -> np.ndarray:
    """``compute()``, or the array kept for the same ``kind``, ``parts`` (arrays and scalars)
    and source files ``sources`` (the modules whose code makes it)."""
    folder = cache_root() / "derived"
    try:
        path = folder / f"{kind}-{_digest(kind, parts, sources)}.npy"
    except OSError:   # the code's source is not there to read (a frozen install): never kept
        return np.asarray(compute())
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError):
        pass
    value = np.asarray(compute())
    tmp = None
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=folder)
        with open(fd, "wb") as f:
            np.save(f, value, allow_pickle=False)
        Path(tmp).replace(path)   # whole or not at all: a reader never sees half an entry
    except OSError:   # a read-only or full cache: the value is still right, only not kept
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
    return value
