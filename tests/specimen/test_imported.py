"""Packings read from a file (specimen.imported): the same specimen as the generated one, YADE's
text layout with comments and blank lines, LAMMPS data files, and every malformed file refused
with its name and line number."""
import dataclasses
import re

import numpy as np
import pytest

from helpers import small_spec
from lmpdem import Numerics, ParameterError, RunOutput, UniaxialLoading, UniaxialTest, build_specimen
from lmpdem.io.packing_files import write_lammps, write_text
from lmpdem.specimen.imported import PackingSource


@pytest.fixture(scope="module")
def generated():
    return build_specimen(small_spec())


def imported(generated, path, **kw):
    return build_specimen(dataclasses.replace(generated.spec, source=PackingSource(str(path), **kw)))


def same_specimen(a, b):
    for name in ("positions", "radii", "bonds", "role", "phase"):
        assert np.array_equal(getattr(a.scene, name), getattr(b.scene, name)), name


def test_yade_text_file_with_comments_blank_lines_and_header_imports_and_runs(generated, tmp_path):
    """YADE's export.text writes '%g' with tabs: six digits, so the spheres are close to (not
    equal to) the generated ones; the specimen still starts stress-free and runs."""
    sc = generated.scene
    rows = "\n".join("%g\t%g\t%g\t%g" % (*sc.positions[k], sc.radii[k]) + ("\n" if k % 50 == 0 else "")
                     for k in range(sc.n_particles))
    path = tmp_path / "yade.txt"
    path.write_text(f"#format x_y_z_r\n# exported by YADE\n\n{rows}\n\n# end\n")
    sp = imported(generated, path)
    assert sp.scene.n_particles == sc.n_particles
    assert np.allclose(sp.scene.positions, sc.positions, rtol=0, atol=1e-7)
    assert abs(sp.scene.n_bonds - sc.n_bonds) <= 2 and np.array_equal(sp.scene.role, sc.role)
    assert sp.stats["packing_file"] == str(path) and len(sp.stats["packing_file_sha256"]) == 64
    test = UniaxialTest(sp, UniaxialLoading("compression", strain_rate=1.0, final_strain=3e-5),
                        Numerics(), RunOutput(progress=False))
    assert 200 <= test.total_steps <= 1000
    s = test.run(tmp_path / "run.h5")
    assert s["steps"] == test.total_steps and s["peak_stress"] > 0
    assert s["n_bonds_broken"] == 0 and s["energy_balance_error"] < 1e-2


def test_csv_with_header_and_own_column_order(generated, tmp_path):
    sc = generated.scene
    path = tmp_path / "p.csv"
    rows = (",".join(repr(float(v)) for v in (2 * sc.radii[k], *sc.positions[k, :2]))
            for k in range(sc.n_particles))
    path.write_text("d,x,y\n" + "\n".join(rows) + "\n")
    same_specimen(imported(generated, path, columns="d x y"), generated)
    with pytest.raises(ParameterError, match=r"p.csv:1: the header names the columns 'd x y'"):
        imported(generated, path, columns="x y d")


@pytest.mark.parametrize("style", ["sphere", "bpm/sphere"])
def test_lammps_data_files(generated, tmp_path, style):
    path = tmp_path / "p.data"
    write_lammps(path, generated.scene, style)
    same_specimen(imported(generated, path), generated)
    if style == "bpm/sphere":
        # the file's bonds: drop one, and the pair is refused as an unbonded overlap
        same_specimen(imported(generated, path, use_file_bonds=True), generated)
        sc = generated.scene
        i, j = sc.bonds.T
        deepest = int(np.argmax(sc.radii[i] + sc.radii[j] - np.linalg.norm(sc.positions[i] - sc.positions[j], axis=1)))
        text = path.read_text().splitlines()
        at = text.index("Bonds") + 2 + deepest
        a, b = (int(v) for v in text[at].split()[2:])
        del text[at]
        text = [f"{generated.scene.n_bonds - 1} bonds" if ln.endswith(" bonds") else ln for ln in text]
        path.write_text("\n".join(text) + "\n")
        atoms = text.index("Atoms # bpm/sphere") + 2
        lines = [atoms + i for i in (a, b)]   # atom i on the i-th line of the section
        with pytest.raises(ParameterError, match=rf"p.data:{lines[0]} and line {lines[1]}: the spheres "
                                                 r"overlap by .* without a bond"):
            imported(generated, path, use_file_bonds=True)
    else:
        with pytest.raises(ParameterError, match="p.data: import.use_file_bonds is set but the file "
                                                 "has no Bonds section"):
            imported(generated, path, use_file_bonds=True)


def test_image_flags_are_unwrapped_and_ids_sorted(generated, tmp_path):
    sc = generated.scene
    lo, hi = -0.1, 0.1
    rows = [f"{k + 1} 1 {float(2 * sc.radii[k])!r} 2500 {float(sc.positions[k, 0] - (hi - lo))!r} "
            f"{float(sc.positions[k, 1])!r} 0.0 1 0 0" for k in range(sc.n_particles)]
    text = ["title", f"{sc.n_particles} atoms", "1 atom types", f"{lo} {hi} xlo xhi",
            f"{lo} {hi} ylo yhi", "-0.01 0.01 zlo zhi", "", "Atoms # sphere", "", *rows[::-1]]
    path = tmp_path / "img.data"
    path.write_text("\n".join(text) + "\n")
    sp = imported(generated, path)
    assert np.allclose(sp.scene.positions, sc.positions, rtol=0, atol=1e-15)
    assert np.array_equal(sp.scene.radii, sc.radii)


def test_cut_to_outline_keeps_the_spheres_wholly_inside(generated, tmp_path):
    """A larger packing shifted into place: only spheres wholly inside the outline are kept."""
    sc = generated.scene
    extra = np.array([[-0.004, 0.01, 0.0], [0.0301, 0.02, 0.0]])   # outside / poking out
    x = np.vstack([sc.positions, extra])
    r = np.concatenate([sc.radii, [1e-3, 1e-3]])
    path = tmp_path / "big.txt"
    write_text(path, x, r)
    with pytest.raises(ParameterError, match=rf"big.txt:{sc.n_particles + 3}: the centre .* lies "
                                             "outside the specimen outline"):
        imported(generated, path)
    sp = imported(generated, path, cut_to_outline=True)
    inside = generated.spec.outline.contains(sc.positions, sc.radii)
    assert np.array_equal(sp.scene.positions, sc.positions[inside])


@pytest.mark.parametrize("line, message", [
    ("0.01 0.01 0.0", r"bad.txt:4: 3 values, expected 4 \(import.columns = 'x y z r'\)"),
    ("0.01 0.01 0.0 -0.001", r"bad.txt:4: radius -0.001 m must be positive"),
    ("0.01 nan 0.0 0.001", r"bad.txt:4: not a finite number"),
    ("0.01 0.01 0.0 1e-3x", r"bad.txt:4: value 4 is text, not a number$"),
    ("0.01 0.01 0.002 0.001", r"bad.txt:4: z = 0.002 m, but a 2D specimen"),
    ("0.0101 0.0101 0.0 0.001", r"bad.txt:3 and line 4: one centre lies inside the other sphere"),
])
def test_malformed_text_files_name_the_file_and_line(generated, tmp_path, line, message):
    path = tmp_path / "bad.txt"
    path.write_text(f"# x y z r\n\n0.01 0.01 0.0 0.001\n{line}\n0.02 0.02 0.0 0.001\n")
    with pytest.raises(ParameterError, match=message):
        imported(generated, path)


def test_unbonded_overlap_beyond_the_limit(generated, tmp_path):
    """Grains of one plate may overlap (they never interact); a specimen grain overlapping a
    plate grain is bonded by range, stress-free; left unbonded by the file's bonds it would
    start with a contact force: refused beyond import.max_overlap."""
    x = [(0.010, 0.001), (0.0115, 0.001), (0.010, 0.0028)]   # bottom plate, bottom plate, specimen
    rows = [f"{k + 1} 0 1 0.002 2500 {a!r} {b!r} 0.0" for k, (a, b) in enumerate(x)]
    text = ["three spheres", "3 atoms", "0 bonds", "1 atom types", "-0.1 0.1 xlo xhi",
            "-0.1 0.1 ylo yhi", "-0.1 0.1 zlo zhi", "", "Atoms # bpm/sphere", "", *rows, "", "Bonds", ""]
    path = tmp_path / "plate.data"
    path.write_text("\n".join(text) + "\n")
    sp = imported(generated, path)
    assert sp.scene.role.tolist() == [1, 1, 0] and sp.scene.bonds.tolist() == [[0, 2]]
    with pytest.raises(ParameterError, match=r"plate.data:11 and line 13: the spheres overlap by 0.2 "
                                             r"of the smaller radius without a bond \(import.max_overlap = 0.01\)"):
        imported(generated, path, use_file_bonds=True)
    assert imported(generated, path, use_file_bonds=True, max_overlap=0.25).scene.n_bonds == 0


def _atom(lines):
    return lines.index("Atoms # bpm/sphere") + 2


def _bond(lines):
    return lines.index("Bonds") + 2


def _set(lines, k, text):
    lines[k] = text
    return lines


@pytest.mark.parametrize("edit, message", [
    (lambda t: _set(t, _atom(t) - 2, "Atoms # granular"), r"p.data:\d+: the Atoms section names an atom style import does not read"),
    (lambda t: _set(t, _atom(t), t[_atom(t)] + " 0"), r"p.data:\d+: 9 values; atom style bpm/sphere has 8 or 11"),
    (lambda t: _set(t, _atom(t) + 1, "1" + t[_atom(t) + 1][1:]), r"p.data:\d+: atom id 1 appears twice"),
    (lambda t: _set(t, _bond(t), t[_bond(t)] + " 7"), r"p.data:\d+: a bond is 'id type atom1 atom2'"),
    (lambda t: _set(t, _bond(t), "1 1 9999 1"), r"p.data:\d+: bond between atoms 9999 and 1: no such atom"),
    (lambda t: _set(t, 2, "5 atoms"), r"p.data:3: 5 atoms declared, the Atoms section has \d+"),
])
def test_malformed_lammps_files(generated, tmp_path, edit, message):
    path = tmp_path / "p.data"
    write_lammps(path, generated.scene, "bpm/sphere")
    path.write_text("\n".join(edit(path.read_text().splitlines())) + "\n")
    with pytest.raises(ParameterError, match=message):
        imported(generated, path, use_file_bonds=True)


def test_source_parameters_are_checked():
    with pytest.raises(ParameterError, match="import.columns = 'x y q r': unknown column 'q'"):
        PackingSource("a.txt", columns="x y q r")
    with pytest.raises(ParameterError, match="needs x, y, one of r or d"):
        PackingSource("a.txt", columns="x y z r d")
    with pytest.raises(ParameterError, match="import.format = 'vtk' is not one of"):
        PackingSource("a.txt", format="vtk")
    with pytest.raises(ParameterError, match=r"import.max_overlap = 2 is outside"):
        PackingSource("a.txt", max_overlap=2)


def test_radii_too_small_for_lammps_bins_are_refused_naming_the_file(generated, tmp_path):
    """A radius of 1e-30 m (a wrong column or unit) failed at step 0 inside LAMMPS ('Domain too
    large for neighbor bins' / 'Box bounds are invalid'); it is refused with the file and line."""
    path = tmp_path / "tiny.txt"
    path.write_text("0.01 0.01 0 1e-30\n0.02 0.02 0 3e-30\n")
    with pytest.raises(ParameterError, match=r"tiny.txt:2: the largest radius 3e-30 m is too small "
                                             r"for the 0.03 x 0.03 m specimen .*import.columns"):
        imported(generated, path)


@pytest.mark.parametrize("rows", ["0.015 0.015 0 0.001\n",
                                  "0.005 0.015 0 0.001\n0.025 0.015 0 0.001\n0.015 0.008 0 0.001\n"],
                         ids=["one sphere", "no bond"])
def test_specimens_without_bonds_need_model_timestep_and_then_run_checks(generated, tmp_path, rows):
    """No pair and no plate spring: no time step can be derived (a one-line error naming
    model.timestep); with one given, the run's checks no longer divide by omega_max = 0."""
    from lmpdem import StabilityError

    from lmpdem.specimen.plates import Plates

    path = tmp_path / "free.txt"
    path.write_text(rows)
    spec = dataclasses.replace(generated.spec, source=PackingSource(str(path)),
                               plates=Plates("wall", 2e-3))
    sp = build_specimen(spec)
    assert sp.scene.n_bonds == 0
    loading = UniaxialLoading("compression", strain_rate=1.0, final_strain=1e-4)
    with pytest.raises(StabilityError, match="set model.timestep"):
        UniaxialTest(sp, loading, Numerics(), RunOutput(progress=False))
    test = UniaxialTest(sp, loading, Numerics(timestep=1e-7), RunOutput(progress=False))
    assert test.timestep.dt == 1e-7 and test.timestep.limit.dt_limit == float("inf")
    assert any("bonds per grain" in w for w in test.warnings())


def test_an_error_never_echoes_the_file_s_text(generated, tmp_path):
    """--set import.file=/etc/shadow as root: the error names the line, not what is on it."""
    path = tmp_path / "shadow"
    path.write_text("root:$6$secretsalt$hash:19000:0:99999:7:::\nhunter2 pass 3 4\n")
    with pytest.raises(ParameterError) as err:
        imported(generated, path)
    assert "secret" not in str(err.value) and "hunter2" not in str(err.value)
    assert re.fullmatch(rf"{re.escape(str(path))}:\d+: value \d+ is text, not a number", str(err.value))
