"""Derived arrays kept on disk under a hash of every input and of the code that makes them.

A run of a cached packing still found its pairs (scipy's k-d tree: three searches) and its
stability limit (an eigensolver) again, and imported scipy for them: most of a short run's
start-up beside `lmp` running the same deck.  They are pure functions of their inputs, so the
value kept under the hash is the value that would be computed, bit for bit (``np.save`` keeps
dtype and bytes).  The entries live beside the packing cache ($LMPDEM_CACHE, default
~/.cache/lmpdem, folder ``derived``), written as its entries are (``write_whole``); a missing,
unreadable or foreign entry is computed again.
"""
from __future__ import annotations

import contextlib
import hashlib
import os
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
    try:
        folder.mkdir(parents=True, exist_ok=True)
        write_whole(path, lambda tmp: np.save(tmp, value, allow_pickle=False))
    except OSError:   # a read-only or full cache: the value is still right, only not kept
        pass
    return value


def write_whole(path: Path, write: Callable[[Path], None]) -> None:
    """``write(tmp)`` to a temporary file beside ``path`` (this process' own), then renamed over
    it: a kill, or another process writing the same entry, never leaves half an entry there."""
    tmp = path.with_name(f"{path.stem}.{os.getpid()}.tmp{path.suffix}")
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
