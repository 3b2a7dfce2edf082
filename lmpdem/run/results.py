"""The results file of a run (HDF5; schema: docs/results.md): its writer (its reader:
``reader``).

``ResultsFile`` writes attributes, time series extended and flushed at every output (a killed
run leaves everything up to the last flush readable), snapshots, and the broken-bond log, each
with its unit (``units``); only rank 0 writes.  SI units.
"""
from __future__ import annotations

import errno
import json
import os
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from ..errors import DiskFull
from .units import ATTRS, BREAKS, SERIES, SNAPSHOT

SERIES_CHUNK = 256
FLUSH_S = 1.0   # seconds of outputs a killed run may lose at most
MODE_CODE = {"tension": 1, "shear": 2}
#: how a run ended (attribute ``status``); ``complete`` is 1 for the first two only
STATUSES = ("finished", "stopped", "failed", "interrupted")
#: attributes written when a run ends (a resumed run removes them until it ends again)
FINAL_ATTRS = ("status", "complete", "stop_reason", "error_type", "error_message", "error_step",
               "wall_time_s", "steps", "energy_balance_error_max", "untrustworthy")
#: bytes kept free on the results file's disk, for the final record and closing the file: a
#: block is written only if this much stays free after it (a ballast file holds it meanwhile)
RESERVE = 256 * 1024
BYTES_PER_VALUE = 8
HDF5_OVERHEAD = 16 * 1024   # metadata written with a block (B-tree nodes, object headers)
#: what the final record (attributes, closing the file) may need of the released reserve
FINAL_MARGIN = 64 * 1024


def free_bytes(path) -> int:
    """Free bytes on the file system of ``path`` (for this user)."""
    return shutil.disk_usage(Path(path)).free


class ResultsFile:
    """Writes one results file (rank 0 only; the other ranks' calls do nothing).  Rows are held
    back and written in blocks (at least every FLUSH_S seconds): one row at a time would pay
    HDF5's per-dataset bookkeeping at every output.

    ``resume``: the checkpoint record of an existing file (``checkpoint_of``) whose run goes on:
    the file is opened for appending, cut back to what it held at that checkpoint.

    A new file is written under a temporary name beside ``path`` and replaces ``path`` (an
    older file of that name, with ``--overwrite``) atomically at its first flush of output
    rows: a run refused or failing before its first output leaves the old file as it was.
    A full disk never corrupts what was flushed: a block is written only while ``RESERVE``
    bytes stay free (held meanwhile by ``ballast``, a file in the run folder, released for the
    final record); otherwise ``DiskFull`` is raised and the file still reads up to its last
    flush."""

    def __init__(self, path, attrs: dict, rank: int = 0, resume: dict | None = None,
                 ballast: Path | None = None):
        import h5py

        self.rank = rank
        self.final = Path(path)
        self.path = self.final
        self.kept_old = False   # the run ended before its first output: the old file stayed
        self.dropped = 0        # rows held back that a full disk left no room for
        self.f = None
        self._ballast = ballast
        self.n = 0            # rows recorded (written or held back)
        self.n_breaks = 0
        self.n_snap = 0
        self._rows, self._new_breaks, self._ds = [], [], {}
        self._written = time.monotonic()
        if rank != 0:
            return
        self._hold_ballast()
        if resume is not None:
            self._reopen(resume)
            return
        from ..engine.simulation import default_mode

        fd, tmp = tempfile.mkstemp(prefix=f".{self.final.name}.", suffix=".new", dir=self.final.parent)
        default_mode(fd)
        os.close(fd)
        self.path = Path(tmp)
        # default (earliest) file format: no consistency flags, so a killed run stays readable
        self.f = h5py.File(self.path, "w")
        for k, v in attrs.items():
            self.f.attrs[k] = v if isinstance(v, (int, float, str, np.ndarray)) else json.dumps(v)
        self.f.attrs["units"] = json.dumps(ATTRS)   # of the numeric attributes, those written later too
        self.series = self.f.create_group("series")
        self.snapshots = self.f.create_group("snapshots")
        self.breaks = self.f.create_dataset(
            "breaks", shape=(0,), maxshape=(None,), chunks=(SERIES_CHUNK,), fletcher32=True,
            dtype=[("step", "i8"), ("time", "f8"), ("id_a", "i8"), ("id_b", "i8"), ("mode", "i1"),
                   ("x", "f8"), ("y", "f8"), ("z", "f8"), ("F_n", "f8"), ("F_s", "f8"),
                   ("energy", "f8")])
        self.breaks.attrs["mode_codes"] = json.dumps(MODE_CODE)
        self.breaks.attrs["units"] = json.dumps(BREAKS)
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

    def _hold_ballast(self) -> None:
        if self._ballast is None:
            return
        have = self._ballast.stat().st_size if self._ballast.is_file() else 0
        if have < RESERVE and free_bytes(self.final.parent) < RESERVE - have + RESERVE:
            raise DiskFull(f"-o {self.final}: {free_bytes(self.final.parent) / 1e3:.0f} kB free "
                           f"on its disk; a run needs at least {2 * RESERVE / 1e3:.0f} kB: free "
                           "some space or write elsewhere")
        with open(self._ballast, "wb") as f:
            f.write(b"\0" * RESERVE)
            f.flush()
            os.fsync(f.fileno())

    def release_ballast(self) -> None:
        """Free the reserved space (for the final record, or because the run ends)."""
        if self._ballast is not None:
            self._ballast.unlink(missing_ok=True)

    def _block_bytes(self, keys) -> int:
        """Bytes the next block allocates: the series chunks it starts, the breaks, metadata."""
        n0 = self.n - len(self._rows)
        chunks = sum(-(-self.n // SERIES_CHUNK) - (-(-n0 // SERIES_CHUNK) if k in self._ds else 0)
                     for k in keys)
        breaks = -(-(self.n_breaks + len(self._new_breaks)) // SERIES_CHUNK) - -(-self.n_breaks // SERIES_CHUNK)
        return ((chunks * BYTES_PER_VALUE + breaks * self.breaks.dtype.itemsize) * SERIES_CHUNK
                + HDF5_OVERHEAD)

    def guard(self, need: int, keep: int = RESERVE) -> None:
        """DiskFull unless ``need`` bytes can be written on the file's disk with ``keep`` left
        free (rank 0; the other ranks write nothing)."""
        if self.f is None:
            return
        free = free_bytes(self.final.parent)
        if free < need + keep:
            raise DiskFull(f"the disk of {self.final} is full ({free / 1e3:.0f} kB free, "
                           f"{(need + keep) / 1e3:.0f} kB needed for the next output); the file "
                           "holds the run up to its last output: free space, then resume it "
                           f"(lmpdem run {self.final} --resume) if it has a checkpoint")

    def write(self, final: bool = False):
        """Write the rows and breaks held back and flush the file (a killed run's file holds
        everything up to here).  ``final``: the ballast is released, the block may use the
        reserve but for FINAL_MARGIN; rows that do not fit are dropped rather than written into
        the last free bytes."""
        if self.f is None:
            return
        if not (self._rows or self._new_breaks):
            self.f.flush()
            return self._place()
        keys = list(dict.fromkeys(k for row in self._rows for k in row))
        try:
            self.guard(self._block_bytes(keys), FINAL_MARGIN if final else RESERVE)
        except DiskFull:
            if not final:
                raise
            self.dropped = len(self._rows)
            self.n -= len(self._rows)
            self._rows, self._new_breaks = [], []
            return
        try:
            self._append(keys)
        except OSError as exc:   # the disk filled between the check and the write?
            if exc.errno not in (errno.ENOSPC, errno.EDQUOT) and free_bytes(self.final.parent) >= RESERVE:
                raise
            self.release_ballast()
            self.f.flush()
            raise DiskFull(f"the disk of {self.final} filled up while writing ({exc}); the file "
                           "holds the run up to its last output") from None
        self._place()

    def _place(self) -> None:
        """Move a new file over its final name once it holds output rows."""
        if self.path != self.final and self.n > 0:
            os.replace(self.path, self.final)
            self.path = self.final

    def _append(self, keys) -> None:
        n0 = self.n - len(self._rows)
        for key in keys:
            ds = self._ds.get(key)
            if ds is None:
                ds = self._ds[key] = self.series.create_dataset(
                    key, shape=(n0,), maxshape=(None,), chunks=(SERIES_CHUNK,), dtype="f8",
                    fillvalue=np.nan, fletcher32=True)
                if key in SERIES:   # a user's own observable has no entry
                    ds.attrs["unit"] = SERIES[key]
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
        self.guard(sum(np.asarray(v).nbytes for v in arrays.values()) + HDF5_OVERHEAD)
        g = self.snapshots.require_group(f"{index:05d}")
        for k, v in attrs.items():
            g.attrs[k] = v
        g.attrs["units"] = json.dumps({k: SNAPSHOT[k] for k in g.attrs if k in SNAPSHOT})
        for k, v in arrays.items():
            ds = g.create_dataset(k, data=v, compression="gzip", compression_opts=4,
                                  fletcher32=np.asarray(v).size > 0)
            if k in SNAPSHOT:
                ds.attrs["unit"] = SNAPSHOT[k]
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

    def write_last(self) -> None:
        """The rows still held back, into the space the ballast held (what does not fit is
        dropped: ``rows_dropped_disk_full``)."""
        if self.f is None:
            return
        self.release_ballast()
        self.write(final=True)

    def finish(self, attrs: dict):
        """The final record (how the run ended)."""
        if self.f is None:
            return
        self.write_last()
        if self.dropped:
            attrs = {**attrs, "rows_dropped_disk_full": self.dropped}
        for k, v in attrs.items():
            self.f.attrs[k] = v if isinstance(v, (int, float, str)) else json.dumps(v)
        self.f.close()
        self.f = None
        if self.path != self.final:
            if self.n > 0 or not self.final.exists():
                os.replace(self.path, self.final)
            else:   # ended before its first output: the old file is kept
                self.path.unlink()
                self.kept_old = True
            self.path = self.final
