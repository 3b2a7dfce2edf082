"""The results file of a run (HDF5; schema: docs/results.md): its writer and its reader.

``ResultsFile`` writes attributes, time series extended and flushed at every output (a killed
run leaves everything up to the last flush readable), snapshots, and the broken-bond log; only
rank 0 writes.  ``read`` returns everything in a file.  SI units.
"""
from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ParameterError

SERIES_CHUNK = 256
FLUSH_S = 1.0   # seconds of outputs a killed run may lose at most
MODE_CODE = {"tension": 1, "shear": 2}
#: how a run ended (attribute ``status``); ``complete`` is 1 for the first two only
STATUSES = ("finished", "stopped", "failed", "interrupted")
#: attributes written when a run ends (a resumed run removes them until it ends again)
FINAL_ATTRS = ("status", "complete", "stop_reason", "error_type", "error_message", "error_step",
               "wall_time_s", "steps", "energy_balance_error_max")


class ResultsFile:
    """Writes one results file (rank 0 only; the other ranks' calls do nothing).  Rows are held
    back and written in blocks (at least every FLUSH_S seconds): one row at a time, HDF5's
    per-dataset bookkeeping cost 70 ms per output.

    ``resume``: the checkpoint record of an existing file (``checkpoint_of``) whose run goes on:
    the file is opened for appending, cut back to what it held at that checkpoint."""

    def __init__(self, path, attrs: dict, rank: int = 0, resume: dict | None = None):
        import h5py

        self.rank = rank
        self.path = path
        self.f = None
        self.n = 0            # rows recorded (written or held back)
        self.n_breaks = 0
        self.n_snap = 0
        self._rows, self._new_breaks, self._ds = [], [], {}
        self._written = time.monotonic()
        if rank != 0:
            return
        if resume is not None:
            self._reopen(resume)
            return
        # default (earliest) file format: no consistency flags, so a killed run stays readable
        self.f = h5py.File(path, "w")
        for k, v in attrs.items():
            self.f.attrs[k] = v if isinstance(v, (int, float, str, np.ndarray)) else json.dumps(v)
        self.series = self.f.create_group("series")
        self.snapshots = self.f.create_group("snapshots")
        self.breaks = self.f.create_dataset(
            "breaks", shape=(0,), maxshape=(None,), chunks=(SERIES_CHUNK,),
            dtype=[("step", "i8"), ("time", "f8"), ("id_a", "i8"), ("id_b", "i8"), ("mode", "i1"),
                   ("x", "f8"), ("y", "f8"), ("z", "f8"), ("F_n", "f8"), ("F_s", "f8"),
                   ("energy", "f8")])
        self.breaks.attrs["mode_codes"] = json.dumps(MODE_CODE)
        self.f.flush()

    def record(self, row: dict, new_breaks=()):
        """One output row and the breaks since the last one; written with the rows before it
        at least every FLUSH_S seconds (and before a snapshot, a checkpoint and the end)."""
        if self.f is None:
            return
        self._rows.append(row)
        self._new_breaks.extend(new_breaks)
        self.n += 1
        if time.monotonic() - self._written >= FLUSH_S:
            self.write()

    def write(self):
        """Write the rows and breaks held back and flush the file (a killed run's file holds
        everything up to here)."""
        if self.f is None:
            return
        n0 = self.n - len(self._rows)
        keys = list(dict.fromkeys(k for row in self._rows for k in row))
        for key in keys:
            ds = self._ds.get(key)
            if ds is None:
                ds = self._ds[key] = self.series.create_dataset(
                    key, shape=(n0,), maxshape=(None,), chunks=(SERIES_CHUNK,), dtype="f8",
                    fillvalue=np.nan)
            ds.resize((self.n,))
            ds[n0:self.n] = [row.get(key, np.nan) for row in self._rows]
        for key, ds in self._ds.items():
            if key not in keys and ds.shape[0] < self.n:
                ds.resize((self.n,))
        if self._new_breaks:
            e = self._new_breaks
            arr = np.array([(b.step, b.time, b.id_a, b.id_b, MODE_CODE[b.mode], b.x, b.y, b.z, b.F_n,
                             b.F_s, b.energy) for b in e], dtype=self.breaks.dtype)
            self.breaks.resize((self.n_breaks + len(arr),))
            self.breaks[self.n_breaks:] = arr
            self.n_breaks += len(arr)
        self._rows, self._new_breaks = [], []
        self.f.flush()
        self._written = time.monotonic()

    def snapshot(self, attrs: dict, arrays: dict) -> int:
        """Write snapshot number ``n_snap`` (returned) from its attributes and arrays."""
        self.n_snap += 1
        self.add_to_snapshot(self.n_snap - 1, attrs, arrays)
        return self.n_snap - 1

    def add_to_snapshot(self, index: int, attrs: dict, arrays: dict):
        """Add attributes and arrays to snapshot ``index`` (created if new)."""
        if self.f is None:
            return
        self.write()
        g = self.snapshots.require_group(f"{index:05d}")
        for k, v in attrs.items():
            g.attrs[k] = v
        for k, v in arrays.items():
            g.create_dataset(k, data=v, compression="gzip", compression_opts=4)
        self.f.flush()

    def _reopen(self, cp: dict):
        import h5py

        self.f = h5py.File(self.path, "r+")
        self.series, self.snapshots, self.breaks = self.f["series"], self.f["snapshots"], self.f["breaks"]
        self._ds = {key: self.series[key] for key in self.series}
        self.n, self.n_breaks, self.n_snap = cp["rows"], cp["breaks"], cp["snapshots"]
        for key in self.series:
            self.series[key].resize((self.n,))
        self.breaks.resize((self.n_breaks,))
        for name in list(self.snapshots):
            if int(name) >= self.n_snap:
                del self.snapshots[name]
        for key in FINAL_ATTRS:
            self.f.attrs.pop(key, None)
        self.f.attrs["resumed_from_step"] = cp["step"]
        self.f.flush()

    def checkpoint(self, record: dict):
        """Note a checkpoint (its step, restart file, and how much of this file it covers)."""
        if self.f is None:
            return
        self.write()
        self.f.attrs["checkpoint"] = json.dumps({**record, "rows": self.n, "breaks": self.n_breaks,
                                                 "snapshots": self.n_snap})
        self.f.flush()

    def max_of(self, key: str) -> float:
        """Largest recorded value of a series (NaN if none; rank != 0: NaN)."""
        if self.f is None:
            return float("nan")
        self.write()
        if key not in self.series or self.n == 0:
            return float("nan")
        return float(np.nanmax(self.series[key][: self.n]))

    def finish(self, attrs: dict):
        if self.f is None:
            return
        self.write()
        for k, v in attrs.items():
            self.f.attrs[k] = v if isinstance(v, (int, float, str)) else json.dumps(v)
        self.f.close()
        self.f = None


@dataclass
class Results:
    attrs: dict
    series: dict
    breaks: np.ndarray
    snapshots: list

    def __getitem__(self, key):
        return self.series[key]


def _open(path):
    """An lmpdem results file, opened for reading; ParameterError naming the file otherwise."""
    import h5py

    p = Path(path)
    if not p.is_file():
        raise ParameterError(f"results file {str(p)!r} does not exist")
    try:
        # no file lock: the file may be open for writing by a run still going on
        f = h5py.File(p, "r", locking=False)
    except OSError as exc:
        raise ParameterError(f"{p}: not an HDF5 results file ({str(exc).split(',')[0]})") from None
    if "lmpdem_version" not in f.attrs:
        f.close()
        raise ParameterError(f"{p}: not an lmpdem results file (no lmpdem_version attribute)")
    return f


def read(path) -> Results:
    """Everything in a results file (also one of a run that was killed: up to its last flush)."""
    with _open(path) as f:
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
        series = {k: np.array(f["series"][k]) for k in f["series"]} if "series" in f else {}
        n = min((len(v) for v in series.values()), default=0)
        series = {k: v[:n] for k, v in series.items()}
        breaks = np.array(f["breaks"]) if "breaks" in f else np.zeros(0)
        snaps = []
        if "snapshots" in f:
            for name in sorted(f["snapshots"]):
                g = f["snapshots"][name]
                snaps.append({"attrs": dict(g.attrs), **{k: np.array(g[k]) for k in g}})
    return Results(attrs, series, breaks, snaps)


def checkpoint_of(path) -> dict | None:
    """The last checkpoint record of a results file (None if it has none)."""
    with _open(path) as f:
        raw = f.attrs.get("checkpoint")
    return None if raw is None else json.loads(raw)

