"""Reading a results file (written by ``results.ResultsFile``; schema: docs/results.md):
``read`` gives its attributes, series and break log at once and its snapshots when asked for
(they can be most of a file's bytes); ``Results.to_dataframe`` gives the series as a table.
SI units (each series' own in ``Results.units``)."""
from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from ..facts import Facts


class Snapshots(Sequence):
    """The snapshots of a results file, each read from the file when asked for (a dict of its
    arrays, with its attributes under ``"attrs"``)."""

    def __init__(self, path, names):
        self.path, self.names = Path(path), list(names)

    def __len__(self) -> int:
        return len(self.names)

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        name = self.names[i]
        f = _open(self.path)
        try:
            with f:
                g = f["snapshots"][name]
                return {"attrs": dict(g.attrs), **{k: np.array(g[k]) for k in g}}
        except DAMAGE as exc:
            raise damaged(self.path, exc) from None


@dataclass(repr=False)
class Results(Facts):
    attrs: dict
    series: dict
    breaks: np.ndarray
    snapshots: Snapshots
    units: dict     # of each series (files written before lmpdem 0.2 have none)

    def facts(self) -> list[tuple[str, str]]:
        a = self.attrs
        return [("file", str(self.snapshots.path)), ("status", str(a.get("status", "incomplete (no final record)"))),
                ("test", f"{a.get('mode', '?')}, {a.get('n_particles', '?')} grains"),
                ("outputs", str(len(self.series.get("step", ())))), ("snapshots", str(len(self.snapshots))),
                ("breaks", str(len(self.breaks)))]

    def __getitem__(self, key):
        return self.series[key]

    def require(self, path, what: str, keys=("step", "strain", "stress")) -> "Results":
        """These results, if they hold output rows of ``keys``; else ParameterError (``what``
        needs them)."""
        missing = [k for k in keys if len(self.series.get(k, ())) == 0]
        if missing:
            raise ParameterError(f"{path}: no output rows ({', '.join(missing)} missing; status "
                                 f"{self.attrs.get('status', 'incomplete')}): nothing to {what}")
        return self

    def to_dataframe(self):
        """The series as a pandas DataFrame, a row per output, each column's unit in
        ``attrs["units"]`` (pandas is optional: ``pip install 'lmpdem[pandas]'``)."""
        try:
            import pandas as pd
        except ImportError:
            raise ParameterError("Results.to_dataframe needs pandas: pip install 'lmpdem[pandas]'") from None
        df = pd.DataFrame(self.series)
        df.attrs["units"] = dict(self.units)
        return df


def _open(path):
    """An lmpdem results file, opened for reading; ParameterError naming the file otherwise."""
    import h5py

    p = Path(path)
    if not p.is_file():
        raise ParameterError(f"results file {str(p)!r} does not exist")
    try:
        # no file lock: the file may be open for writing by a run still going on
        f = h5py.File(p, "r", locking=False)
    except DAMAGE as exc:
        raise ParameterError(f"{p}: not an HDF5 results file ({str(exc).split(',')[0]})") from None
    try:
        ours = "lmpdem_version" in f.attrs
    except DAMAGE as exc:
        f.close()
        raise damaged(p, exc) from None
    if not ours:
        f.close()
        raise ParameterError(f"{p}: not an lmpdem results file (no lmpdem_version attribute)")
    return f


#: what h5py raises on a damaged file (a checksum that fails, a broken B-tree, a bad header)
DAMAGE = (OSError, KeyError, ValueError, RuntimeError, TypeError, IndexError)


def damaged(path, exc) -> ParameterError:
    """The one-line error for a results file whose bytes are damaged."""
    text = str(exc).split("\n")[0][:160] or type(exc).__name__
    return ParameterError(f"{path}: the results file is damaged ({text}); rerun it, or resume it "
                          "from its checkpoint if it has one")


def read(path) -> Results:
    """Everything in a results file (also one of a run that was killed: up to its last flush),
    the snapshots read when used; ParameterError naming the file if it is damaged (every
    dataset carries a checksum)."""
    f = _open(path)
    try:
        with f:
            return _read(f, path)
    except DAMAGE as exc:
        raise damaged(path, exc) from None


def _read(f, path) -> Results:
    attrs = {}
    for k, v in f.attrs.items():
        if isinstance(v, bytes):
            v = v.decode()
        if isinstance(v, str) and v[:1] in "{[":
            try:
                v = json.loads(v)
            except ValueError:
                pass
        attrs[k] = v.item() if isinstance(v, np.generic) else v
    group = f["series"] if "series" in f else {}
    series = {k: np.array(group[k]) for k in group}
    units = {k: group[k].attrs["unit"] for k in group if "unit" in group[k].attrs}
    n = min((len(v) for v in series.values()), default=0)
    series = {k: v[:n] for k, v in series.items()}
    breaks = np.array(f["breaks"]) if "breaks" in f else np.zeros(0)
    snaps = Snapshots(path, sorted(f["snapshots"]) if "snapshots" in f else ())
    return Results(attrs, series, breaks, snaps, units)


def checkpoint_of(path) -> dict | None:
    """The last checkpoint record of a results file (None if it has none)."""
    with _open(path) as f:
        raw = f.attrs.get("checkpoint")
    if raw is None:
        return None
    try:
        record = json.loads(raw)
        if not isinstance(record, dict) or not {"step", "restart", "stage", "stage_done"} <= set(record):
            raise ValueError("not a checkpoint record")
        return record
    except (ValueError, TypeError) as exc:
        raise damaged(path, f"its checkpoint record: {exc}") from None
