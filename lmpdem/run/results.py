"""The results file of a run (HDF5; schema: docs/results.md): its writer and its reader.

``ResultsFile`` writes attributes, time series extended and flushed at every output (a killed
run leaves everything up to the last flush readable), snapshots, and the broken-bond log; only
rank 0 writes.  ``read`` returns everything in a file.  SI units.
"""
from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np

SERIES_CHUNK = 256
MODE_CODE = {"tension": 1, "shear": 2}


class ResultsFile:
    """Writes one results file (rank 0 only; the other ranks' calls do nothing)."""

    def __init__(self, path, attrs: dict, rank: int = 0):
        import h5py

        self.rank = rank
        self.path = path
        self.f = None
        self.n = 0
        self.n_breaks = 0
        self.n_snap = 0
        if rank != 0:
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
        if self.f is None:
            return
        for key, value in row.items():
            if key not in self.series:
                self.series.create_dataset(key, shape=(self.n,), maxshape=(None,),
                                           chunks=(SERIES_CHUNK,), dtype="f8",
                                           fillvalue=np.nan)
            ds = self.series[key]
            ds.resize((self.n + 1,))
            ds[self.n] = value
        self.n += 1
        for key in self.series:
            if self.series[key].shape[0] < self.n:
                self.series[key].resize((self.n,))
        if new_breaks:
            arr = np.array([(e.step, e.time, e.id_a, e.id_b, MODE_CODE[e.mode], e.x, e.y, e.z, e.F_n,
                             e.F_s, e.energy) for e in new_breaks], dtype=self.breaks.dtype)
            self.breaks.resize((self.n_breaks + len(arr),))
            self.breaks[self.n_breaks:] = arr
            self.n_breaks += len(arr)
        self.f.flush()

    def snapshot(self, attrs: dict, arrays: dict) -> int:
        """Write snapshot number ``n_snap`` (returned) from its attributes and arrays."""
        self.n_snap += 1
        self.add_to_snapshot(self.n_snap - 1, attrs, arrays)
        return self.n_snap - 1

    def add_to_snapshot(self, index: int, attrs: dict, arrays: dict):
        """Add attributes and arrays to snapshot ``index`` (created if new)."""
        if self.f is None:
            return
        g = self.snapshots.require_group(f"{index:05d}")
        for k, v in attrs.items():
            g.attrs[k] = v
        for k, v in arrays.items():
            g.create_dataset(k, data=v, compression="gzip", compression_opts=4)
        self.f.flush()

    def max_of(self, key: str) -> float:
        """Largest recorded value of a series (NaN if none; rank != 0: NaN)."""
        if self.f is None or key not in self.series or self.n == 0:
            return float("nan")
        return float(np.nanmax(self.series[key][: self.n]))

    def finish(self, attrs: dict):
        if self.f is None:
            return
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


def read(path) -> Results:
    """Everything in a results file (also one of a run that was killed: up to its last flush)."""
    import h5py

    # no file lock: the file may be open for writing by a run still going on
    with h5py.File(path, "r", locking=False) as f:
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
