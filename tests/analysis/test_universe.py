"""The run as an MDAnalysis Universe: over the snapshots and over the LAMMPS dump, with radii,
roles, bonds, velocities and rotations."""
import warnings

import numpy as np
import pytest

from lmpdem import read_results
from lmpdem.analysis import dump_universe, snapshot_universe
from lmpdem.analysis.rotations import rotation_angle


def test_universe_over_the_snapshots(tension_run):
    raw = read_results(tension_run)
    u = snapshot_universe(tension_run)
    first = raw.snapshots[0]
    assert u.atoms.n_atoms == len(first["id"]) and len(u.trajectory) == 4
    assert len(u.bonds) == len(first["bonds"])
    assert u.select_atoms("resname TOP").n_atoms == np.sum(first["role"] == 2)
    assert u.atoms.radii == pytest.approx(first["radius"][np.argsort(first["id"])])
    u.trajectory[2]
    snap = raw.snapshots[2]
    o = np.argsort(snap["id"])
    ts = u.trajectory.ts
    assert ts.positions == pytest.approx(snap["x"][o].astype(np.float32))      # float32 in MDAnalysis
    assert ts.velocities == pytest.approx(snap["v"][o].astype(np.float32))
    assert ts.data["strain"] == snap["attrs"]["strain"]
    assert ts.data["rotation"] == pytest.approx(rotation_angle(snap["quat"][o], 2))
    assert len(ts.data["bonds"]) == len(snap["bonds"])


def test_universe_over_the_dump_keeps_the_positions_where_they_are(tension_run):
    raw = read_results(tension_run)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # MDAnalysis guesses masses it does not need
        u = dump_universe(tension_run)
    assert len(u.trajectory) >= 3
    u.trajectory[0]
    first = raw.snapshots[0]
    o = np.argsort(first["id"])
    # step 0 is in both; the dump writes 6 significant digits
    assert u.trajectory.ts.positions == pytest.approx(first["x"][o], rel=1e-5, abs=1e-8)
    u.trajectory[-1]
    assert u.trajectory.ts.time == pytest.approx(u.trajectory.ts.data["step"] * raw.attrs["timestep"])
    rot = u.trajectory.ts.data["rotation"]
    assert rot.shape == (u.atoms.n_atoms,) and np.abs(rot).max() > 0
