"""A results file's snapshots as frames: plane coordinates, index pairs, window displacements;
errors that name the option producing what is missing."""
import json
import shutil

import h5py
import numpy as np
import pytest

from lmpdem import ParameterError, read_results
from lmpdem.analysis import load
from lmpdem.analysis.readers import displacement, window_displacement


def test_frames_of_a_run(tension_run):
    rec = load(tension_run)
    raw = read_results(tension_run)
    assert len(rec.frames) == len(raw.snapshots) == 4 and rec.dimension == 2
    # an API run records no grading: the specimen's own median and smallest diameters
    assert rec.d50 == pytest.approx(2e-3, rel=0.25) and rec.d_min == pytest.approx(1e-3, rel=0.05)
    f = rec.frame_at(4.5e-4)
    assert abs(f.strain) == pytest.approx(4.5e-4, rel=0.05)
    snap = raw.snapshots[2]
    order = np.argsort(snap["id"])
    assert np.array_equal(f.x, snap["x"][order][:, :2]) and np.all(np.diff(f.ids) > 0)
    pairs, fn = f.pairs["bonds"]
    assert np.array_equal(f.ids[pairs], snap["bonds"]) and np.array_equal(fn, snap["bond_force"][:, 0])
    assert f.window_steps == 500 and abs(f.window_strain) > abs(f.strain)
    du = window_displacement(f)
    assert 0 < np.abs(du).max() < 1e-4
    u = displacement(f, rec.reference)
    assert rec.reference.strain == 0 and np.abs(u[f.role == 2, 1]).mean() > 0   # the top plate moved
    assert f.interactions().sum() == 2 * len(f.all_pairs()[0])
    intact = f.pairs["intact"][0]
    assert np.array_equal(f.ids[intact], snap["bonds"][snap["bond_state"] == 1])


def test_grading_of_the_scene_file_wins(tension_run, tmp_path):
    copy = tmp_path / "scene.h5"
    shutil.copy(tension_run, copy)
    with h5py.File(copy, "a") as f:
        f.attrs["scene"] = json.dumps({"grading": {"d50": 3e-3, "d_min": 0.5e-3}})
    rec = load(copy)
    assert (rec.d50, rec.d_min) == (3e-3, 0.5e-3)


def test_missing_snapshot_and_window_name_their_options(tension_run, tmp_path):
    rec = load(tension_run)
    with pytest.raises(ParameterError, match=r"no snapshot near strain 0.002.*output.snapshots"):
        rec.frame_at(2e-3)
    bare = tmp_path / "bare.h5"
    with h5py.File(tension_run) as src, h5py.File(bare, "w") as dst:
        for k, v in src.attrs.items():
            dst.attrs[k] = v
        src.copy("series", dst)
        src.copy("breaks", dst)
        dst.create_group("snapshots")
    with pytest.raises(ParameterError, match="holds no snapshots.*output.snapshots"):
        load(bare)
    f = rec.frames[1]
    f.x_window = None
    with pytest.raises(ParameterError, match="output.fluctuation_window"):
        window_displacement(f)
