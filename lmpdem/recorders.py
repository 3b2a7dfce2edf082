"""Reporters of a run (OpenMM style): each is told the state at an output step and writes it.

``HDF5Recorder`` writes one results file per run (schema: docs/results.md): attributes, time
series extended and flushed at every output (a killed run leaves everything up to the last
flush readable), snapshots, and the broken-bond log.  ``ProgressBar`` prints strain, stress,
steps/s and the time left.  Only rank 0 writes.
"""
from __future__ import annotations

import json
import sys
import time

import numpy as np

SERIES_CHUNK = 256
MODE_CODE = {"tension": 1, "shear": 2}


class HDF5Recorder:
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
            arr = np.array([(e[0], e[1], e[2], e[3], MODE_CODE[e[4]], *e[5:11]) for e in new_breaks],
                           dtype=self.breaks.dtype)
            self.breaks.resize((self.n_breaks + len(arr),))
            self.breaks[self.n_breaks:] = arr
            self.n_breaks += len(arr)
        self.f.flush()

    def snapshot(self, attrs: dict, arrays: dict):
        if self.f is None:
            return
        g = self.snapshots.create_group(f"{self.n_snap:05d}")
        for k, v in attrs.items():
            g.attrs[k] = v
        for k, v in arrays.items():
            g.create_dataset(k, data=v, compression="gzip", compression_opts=4)
        self.n_snap += 1
        self.f.flush()

    def finish(self, attrs: dict):
        if self.f is None:
            return
        for k, v in attrs.items():
            self.f.attrs[k] = v if isinstance(v, (int, float, str)) else json.dumps(v)
        self.f.close()
        self.f = None


class ProgressBar:
    """One line, rewritten in place on a terminal (else a line per 5 % of the run)."""

    def __init__(self, total_steps: int, stream=None, rank: int = 0):
        self.total = max(int(total_steps), 1)
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty()
        self.t0 = time.perf_counter()
        self.step0 = None
        self.last_pct = -5
        self.rank = rank

    def update(self, step: int, strain: float, stress: float, broken: int):
        if self.rank != 0:
            return
        if self.step0 is None:
            self.step0 = step
        done = step - self.step0
        elapsed = time.perf_counter() - self.t0
        rate = done / elapsed if elapsed > 0 and done > 0 else 0.0
        left = (self.total - done) / rate if rate > 0 else float("nan")
        pct = 100.0 * done / self.total
        width = 24
        fill = int(width * min(pct, 100) / 100)
        line = (f"[{'#' * fill}{'.' * (width - fill)}] {pct:5.1f}%  strain {strain * 100:+.4f}%  "
                f"stress {stress / 1e6:+8.3f} MPa  broken {broken:6d}  {rate:8.0f} steps/s  "
                f"left {left:6.0f} s")
        if self.tty:
            self.stream.write("\r" + line)
            self.stream.flush()
        elif pct - self.last_pct >= 5 or done >= self.total:
            self.stream.write(line + "\n")
            self.stream.flush()
            self.last_pct = pct

    def close(self):
        if self.rank == 0 and self.tty:
            self.stream.write("\n")
            self.stream.flush()
