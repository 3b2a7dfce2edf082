"""Snapshots for viewers (io.vtk): the .vtu files read back with meshio hold the sphere fields,
the bonds and contacts with their forces and the broken bonds with their mode; the .pvd lists
every snapshot; the LAMMPS dump of the same snapshots opens in MDAnalysis."""
import subprocess
import sys
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from helpers import small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen, read_results
from lmpdem.io.vtk import KIND, export_vtk

STRAINS = (0.0, 1e-3, 2.6e-3)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A 2D compression run past its peak with snapshots before and after breaks."""
    d = tmp_path_factory.mktemp("vtk")
    test = UniaxialTest(build_specimen(small_spec()), UniaxialLoading("compression", 1.0, 2.7e-3),
                        Numerics(), RunOutput(progress=False, snapshots=STRAINS))
    test.run(d / "run.h5")
    out = subprocess.run([sys.executable, "-m", "lmpdem.cli", "export-vtk", str(d / "run.h5"), "-o",
                          str(d / "vtk")], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return read_results(d / "run.h5"), d / "vtk"


def test_pvd_lists_every_snapshot(run):
    res, d = run
    sets = ET.parse(d / "run.pvd").getroot().find("Collection").findall("DataSet")
    assert len(sets) == len(res.snapshots) == len(STRAINS)
    assert [float(s.get("timestep")) for s in sets] == [float(s["attrs"]["time"]) for s in res.snapshots]
    assert all((d / s.get("file")).is_file() for s in sets)


def test_spheres_are_points_with_their_fields(run):
    res, d = run
    for k, snap in enumerate(res.snapshots):
        m = meshio.read(d / f"run_{k:05d}.vtu")
        assert np.array_equal(m.points, snap["x"])
        p = m.point_data
        for name, key in (("radius", "radius"), ("velocity", "v"), ("angular_velocity", "omega"),
                          ("phase", "phase"), ("role", "role"), ("id", "id")):
            assert np.array_equal(p[name], snap[key]), name
        assert m.cells[0].type == "vertex" and len(m.cells[0].data) == len(snap["id"])
        broken = res.breaks[res.breaks["step"] <= snap["attrs"]["step"]]
        expected = np.zeros(len(snap["id"]), int)
        for i in np.concatenate([broken["id_a"], broken["id_b"]]):
            expected[np.flatnonzero(snap["id"] == i)[0]] += 1
        assert np.array_equal(p["broken_bonds"], expected)
    assert res.snapshots[-1]["phase"].max() == 1 and p["broken_bonds"].sum() == 2 * len(broken) > 0


def test_bonds_contacts_and_broken_bonds_are_lines(run):
    res, d = run
    last = res.snapshots[-1]
    m = meshio.read(d / f"run_{len(res.snapshots) - 1:05d}.vtu")
    assert [c.type for c in m.cells] == ["vertex", "line"]
    lines, cd = m.cells[1].data, {k: v[1] for k, v in m.cell_data.items()}
    kind = cd["kind"]
    ids = last["id"][lines]   # the line's end points as atom ids
    bonds, contacts, broken = kind == KIND["bond"], kind == KIND["contact"], kind == KIND["broken"]
    assert np.array_equal(ids[bonds], last["bonds"]) and np.array_equal(cd["bond_state"][bonds], last["bond_state"])
    assert np.array_equal(np.c_[cd["F_n"], cd["F_s"]][bonds], last["bond_force"])
    assert contacts.sum() == len(last["contacts"]) > 0
    assert np.array_equal(np.c_[cd["F_n"], cd["F_s"]][contacts], last["contact_force"])
    b = res.breaks[res.breaks["step"] <= last["attrs"]["step"]]
    assert broken.sum() == len(b) > 0 and len(b) < len(res.breaks)   # breaks after it are not shown
    assert np.array_equal(ids[broken], np.c_[b["id_a"], b["id_b"]])
    assert np.array_equal(cd["mode"][broken], b["mode"]) and set(b["mode"]) <= {1, 2}
    assert np.array_equal(cd["break_step"][broken], b["step"]) and np.array_equal(cd["F_n"][broken], b["F_n"])
    assert np.all(m.cell_data["kind"][0] == KIND["sphere"])
    first = meshio.read(d / "run_00000.vtu")
    assert not np.any(first.cell_data["kind"][1] == KIND["broken"])


def test_lammps_dump_of_the_snapshots_opens_in_mdanalysis(run):
    import MDAnalysis

    res, d = run
    u = MDAnalysis.Universe(str(d / "run.lammpstrj"), format="LAMMPSDUMP")
    assert u.trajectory.n_frames == len(res.snapshots) and u.atoms.n_atoms == len(res.snapshots[0]["id"])
    for ts, snap in zip(u.trajectory, res.snapshots):
        lo = (snap["x"] - snap["radius"][:, None]).min(axis=0)   # MDAnalysis puts the box at 0
        assert np.allclose(u.atoms.positions, snap["x"] - lo, rtol=1e-6, atol=1e-9)
        assert ts.frame >= 0 and ts.data["step"] == snap["attrs"]["step"]


def test_a_results_file_without_snapshots_is_an_error(tmp_path):
    from lmpdem import ParameterError
    from lmpdem.run.results import ResultsFile

    ResultsFile(tmp_path / "none.h5", {"lmpdem_version": "x"}).finish({})

    with pytest.raises(ParameterError, match="no snapshots"):
        export_vtk(tmp_path / "none.h5", tmp_path / "out")
