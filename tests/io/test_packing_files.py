"""Packing files written by lmpdem (io.packing_files) and read back (specimen.imported): the same
spheres to the last digit, `lmpdem export-packing`, scene files that import, and the CLI's exit
status 2 with the file and line of a malformed packing."""
import subprocess
import sys

import numpy as np
import pytest

from helpers import small_spec
from lmpdem import ParameterError, build_specimen
from lmpdem.io import scenefile
from lmpdem.io.packing_files import export_packing, format_for, write_lammps, write_text
from lmpdem.specimen.imported import PackingSource, read_packing

SCENE = """[specimen]
width = 0.03
height = 0.03
depth = 0.02
[plates]
thickness = 2e-3
[grading]
d_min = 1e-3
d50 = 2e-3
d_max = 4e-3
[loading]
strain_rate = 1.0
final_strain = 2e-5
[output]
progress = false
"""


def lmpdem(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "lmpdem.cli", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd)


@pytest.fixture(scope="module")
def specimen():
    return build_specimen(small_spec())


@pytest.mark.parametrize("name", ["p.txt", "p.csv", "p.data"])
def test_export_import_gives_the_same_spheres_to_the_last_digit(specimen, tmp_path, name):
    path = export_packing(specimen, tmp_path / name)
    pk = read_packing(PackingSource(str(path), use_file_bonds=name.endswith(".data")),
                      specimen.spec.outline)
    sc = specimen.scene
    assert np.array_equal(pk.positions, sc.positions) and np.array_equal(pk.radii, sc.radii)
    if name.endswith(".data"):
        assert np.array_equal(pk.bonds, sc.bonds)
    # every number as repr writes it: the text holds the doubles themselves
    text = path.read_text()
    size = 2 * sc.radii[7] if name.endswith(".data") else sc.radii[7]   # LAMMPS: the diameter
    assert repr(float(size)) in text and repr(float(sc.positions[7, 0])) in text


def test_text_layout_is_yades(specimen, tmp_path):
    lines = write_text(tmp_path / "p.txt", specimen.scene.positions, specimen.scene.radii).read_text().splitlines()
    assert lines[0] == "#format x_y_z_r" and lines[1].startswith("#")
    assert len(lines) == 2 + specimen.scene.n_particles and all(len(ln.split()) == 4 for ln in lines[2:])
    # a .csv file gets commas and the CSV header
    assert write_text(tmp_path / "p.csv", [[1.0, 2.0, 0.0]], [0.5]).read_text() == "x,y,z,r\n1.0,2.0,0.0,0.5\n"


def test_lammps_styles(specimen, tmp_path):
    sc = specimen.scene
    bpm = write_lammps(tmp_path / "b.data", sc).read_text()
    assert "Atoms # bpm/sphere" in bpm and f"{sc.n_bonds} bonds" in bpm and "\nBonds\n" in bpm
    plain = write_lammps(tmp_path / "s.data", sc, "sphere").read_text()
    assert "Atoms # sphere" in plain and "bonds" not in plain
    row = plain.split("Atoms # sphere\n\n")[1].splitlines()[0].split()
    assert len(row) == 7 and row[0] == "1" and float(row[2]) == 2 * sc.radii[0]
    assert format_for("a.data", None) == "lammps" and format_for("a.txt", None) == "text"
    with pytest.raises(ParameterError, match="atom style 'atomic'"):
        write_lammps(tmp_path / "x.data", sc, "atomic")


def test_scene_file_imports_relative_to_its_folder(specimen, tmp_path):
    sub = tmp_path / "scenes"
    sub.mkdir()
    export_packing(specimen, sub / "mine.txt")
    (sub / "s.toml").write_text(SCENE + '[import]\nfile = "mine.txt"\n')
    spec = scenefile.load(sub / "s.toml").specimen_spec()
    assert spec.source.file == str(sub / "mine.txt")
    assert np.array_equal(build_specimen(spec).scene.bonds, specimen.scene.bonds)
    (sub / "s.toml").write_text(SCENE + '[import]\nfile = "missing.txt"\n')
    with pytest.raises(ParameterError, match="import.file .*missing.txt' does not exist"):
        scenefile.load(sub / "s.toml")


def test_cli_export_packing_then_run_from_it(tmp_path):
    (tmp_path / "gen.toml").write_text(SCENE)
    out = lmpdem("export-packing", "gen.toml", "-o", "p.data", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert "wrote p.data" in out.stdout and "Bonds" in (tmp_path / "p.data").read_text()
    (tmp_path / "imp.toml").write_text(SCENE + '[import]\nfile = "p.data"\nuse_file_bonds = true\n')
    out = lmpdem("run", "imp.toml", "-o", "imp.h5", "--json", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert '"n_bonds_broken": 0' in out.stdout and (tmp_path / "imp.h5").is_file()


@pytest.mark.parametrize("command", ["export-packing", "run"])
def test_cli_malformed_packing_exits_2_naming_file_and_line(tmp_path, command):
    (tmp_path / "bad.txt").write_text("#format x_y_z_r\n0.01 0.01 0 0.001\n\n0.02 0.02 0\n")
    (tmp_path / "s.toml").write_text(SCENE + '[import]\nfile = "bad.txt"\n')
    out = lmpdem(command, "s.toml", "-o", "o.txt" if command == "export-packing" else "o.h5", cwd=tmp_path)
    assert out.returncode == 2
    (line,) = out.stderr.strip().splitlines()
    assert line == ("lmpdem: error: bad.txt:4: 3 values, expected 4 "
                    "(import.columns = 'x y z r')")


def test_plan_counts_the_imported_spheres(specimen, tmp_path):
    from lmpdem.io.plan import plan

    export_packing(specimen, tmp_path / "p.txt")
    (tmp_path / "s.toml").write_text(SCENE + '[import]\nfile = "p.txt"\n')
    assert plan(scenefile.load(tmp_path / "s.toml"))["expected_particles"] == specimen.scene.n_particles
