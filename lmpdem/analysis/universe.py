"""A run as an MDAnalysis ``Universe``, so that MDAnalysis' own tools work on it: one frame per
snapshot of the results file (``snapshot_universe``) or per frame of the run's LAMMPS dump
(``dump_universe``, ``output.dump_every``).

Topology: one atom per grain (ids, types, radii; residues by role: resname SPEC, BOTTOM, TOP)
and the bonds intact in the first snapshot.  Each frame: positions and velocities, and in
``ts.data`` the orientations ``quat`` (N, 4), the rotations since the start ``rotation`` [rad]
(``rotations.rotation_angle``) and, for snapshots, ``omega``, ``strain``, ``stress``, ``step``,
``time_s`` and the frame's bond list ``bonds`` (atom indices).  Lengths stay in metres and times in
seconds, whatever MDAnalysis' unit labels say; MDAnalysis keeps positions in float32 (about
1e-8 m at 0.1 m), so the analyses of this package read the float64 snapshots instead.
"""
from __future__ import annotations

import numpy as np

from ..engine import ids
from ..errors import ParameterError
from ..run.reader import read
from .rotations import rotation_angle

ROLE_NAMES = ("SPEC", "BOTTOM", "TOP")
DUMP_QUAT = [f"c_{ids.DUMP_QUAT}[{k}]" for k in range(1, 5)]


def _topology(snap: dict):
    import MDAnalysis as mda

    order = np.argsort(snap["id"])
    role = snap["role"][order].astype(int)
    u = mda.Universe.empty(len(order), n_residues=len(ROLE_NAMES), atom_resindex=role,
                           trajectory=False)
    u.add_TopologyAttr("ids", snap["id"][order])
    u.add_TopologyAttr("types", snap["type"][order].astype(str))
    u.add_TopologyAttr("radii", snap["radius"][order])
    u.add_TopologyAttr("resnames", list(ROLE_NAMES))
    ids = snap["id"][order]
    u.add_TopologyAttr("bonds", [tuple(p) for p in np.searchsorted(ids, snap.get("bonds", np.zeros((0, 2), int)))])
    return u, order


def _snapshot_reader():
    """MemoryReader whose frame k also fills ``ts.data`` with the k-th dict of ``frame_data``
    (MemoryReader applies transformations once to its stored coordinates, not per frame)."""
    from MDAnalysis.coordinates.memory import MemoryReader

    class SnapshotReader(MemoryReader):
        def __init__(self, coordinate_array, frame_data=(), **kwargs):
            self.frame_data = list(frame_data)
            super().__init__(coordinate_array, **kwargs)

        def _read_next_timestep(self, ts=None):
            ts = super()._read_next_timestep(ts)
            if self.frame_data:
                ts.data.update(self.frame_data[ts.frame])
            return ts

    return SnapshotReader


def snapshot_universe(path, dimension: int | None = None):
    """An in-memory Universe over the snapshots of results file ``path``."""
    r = read(path)
    if not r.snapshots:
        raise ParameterError(f"{path} holds no snapshots: run it with output.snapshots = [...]")
    dim = int(dimension or r.attrs.get("dimension", 2))
    snaps = list(r.snapshots)   # each read from the file once
    u, order = _topology(snaps[0])
    coords = np.array([s["x"][np.argsort(s["id"])] for s in snaps])
    vels = np.array([s["v"][np.argsort(s["id"])] for s in snaps])
    data = []
    for s in snaps:
        o = np.argsort(s["id"])
        d = {k: float(s["attrs"][k]) for k in ("strain", "stress")}
        d["time_s"] = float(s["attrs"]["time"])     # MDAnalysis' ts.time counts frames here
        d.update(step=int(s["attrs"]["step"]), omega=s["omega"][o],
                 bonds=np.searchsorted(s["id"][o], s.get("bonds", np.zeros((0, 2), int))))
        if "quat" in s:
            d.update(quat=s["quat"][o], rotation=rotation_angle(s["quat"][o], dim))
        data.append(d)
    u.load_new(coords, format=_snapshot_reader(), velocities=vels, order="fac", frame_data=data)
    return u


def dump_lower_corners(dump) -> np.ndarray:
    """Lower box corner (F, 3) [m] of every frame of a LAMMPS dump (MDAnalysis subtracts it)."""
    corners, lines = [], iter(open(dump))
    for line in lines:
        if line.startswith("ITEM: BOX BOUNDS"):
            corners.append([float(next(lines).split()[0]) for _ in range(3)])
    return np.array(corners)


class _DumpFrame:
    """Transformation: positions back to the dump's own origin; quaternion and rotation."""

    def __init__(self, corners, dimension):
        self.corners = corners
        self.dimension = dimension

    def __call__(self, ts):
        ts.positions = ts.positions + self.corners[ts.frame].astype(np.float32)
        if DUMP_QUAT[0] in ts.data:
            q = np.column_stack([ts.data[k] for k in DUMP_QUAT])
            ts.data["quat"] = q
            ts.data["rotation"] = rotation_angle(q, self.dimension)
        return ts


def dump_universe(path):
    """A Universe over the LAMMPS dump of results file ``path`` (``dump.lammpstrj`` in its run
    folder), topology from its first snapshot; ParameterError naming ``output.dump_every`` or
    ``output.snapshots`` if either is missing."""
    from pathlib import Path

    r = read(path)
    dump = Path(r.attrs.get("workdir", Path(path).with_suffix(".run"))) / "dump.lammpstrj"
    if not dump.exists():
        raise ParameterError(f"no LAMMPS dump at {dump}: run with output.dump_every = N (steps)")
    if not r.snapshots:
        raise ParameterError(f"{path} holds no snapshots for the dump's topology: run it with "
                             "output.snapshots = [0.0]")
    u, _ = _topology(r.snapshots[0])
    # dt: the run's time step, so that ts.time = step x dt is the simulated time [s]
    u.load_new(str(dump), format="LAMMPSDUMP", additional_columns=True,
               dt=float(r.attrs.get("timestep", 1.0)))
    u.trajectory.add_transformations(_DumpFrame(dump_lower_corners(dump),
                                                int(r.attrs.get("dimension", 2))))
    return u
