"""Uniaxial compression and tension of small 2D specimens (a couple of hundred grains):
elastic start, peak, softening, failure modes, energy balance within 2 % at every output."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from helpers import compression_sampling, small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen
from lmpdem.errors import ParameterError
from lmpdem.run import reader
from lmpdem.run.summary import summary


def run_small(tmp_path, mode, **kw):
    sp = build_specimen(small_spec(mode))
    # compression peaks near 0.23 % in this small specimen: run until the stress has fallen to
    # half the peak (about 0.25 %, the last snapshot after the first breaks); tension is brittle
    # (peak about 0.04 %)
    strain, stop = (0.012, 0.5) if mode == "compression" else (3e-3, 0.2)
    damping = 0.08 if mode == "compression" else 0.1
    loading = UniaxialLoading(mode, strain_rate=1.0, final_strain=strain, stop_fraction=stop)
    out = compression_sampling(sp, loading, Numerics(damping=damping),
                               RunOutput(progress=False, snapshots=(2e-4, 2.3e-3), **kw))
    test = UniaxialTest(sp, loading, Numerics(damping=damping), out)
    path = tmp_path / f"{mode}.h5"
    return test.run(path), reader.read(path)


@pytest.fixture(scope="module")
def compression(tmp_path_factory):
    return run_small(tmp_path_factory.mktemp("c"), "compression", dump_every=2000)


@pytest.fixture(scope="module")
def tension(tmp_path_factory):
    return run_small(tmp_path_factory.mktemp("t"), "tension")


def check_curve(summary, r, sign):
    s = r.series
    stress = sign * s["stress"]          # positive in the loading direction
    ip = int(np.argmax(stress))
    assert 0 < ip < len(stress) - 1, "the peak lies inside the run"
    # linear elastic start: the first quarter of the pre-peak curve is a straight line
    strain = sign * s["strain"]
    early = (stress > 0.05 * stress[ip]) & (stress < 0.3 * stress[ip]) & (np.arange(len(stress)) < ip)
    fit = np.polyfit(strain[early], stress[early], 1)
    resid = stress[early] - np.polyval(fit, strain[early])
    assert np.max(np.abs(resid)) < 0.03 * stress[ip]
    assert summary["young_modulus"] > 0  # slope of stress over strain, both signed
    # softening after the peak
    assert stress[-1] < 0.6 * stress[ip]
    assert summary["n_bonds_broken"] > 0
    # the balance holds at every output, through failure
    assert np.nanmax(s["balance_error"]) < 0.02, np.nanmax(s["balance_error"])
    assert summary["energy_balance_error"] < 0.02


def test_compression(compression):
    summary, r = compression
    check_curve(summary, r, -1)
    assert summary["peak_stress"] > 0 and summary["strain_at_peak"] < 0


def test_tension_breaks_mostly_in_tension(tension):
    summary, r = tension
    check_curve(summary, r, +1)
    assert summary["n_broken_tension"] > summary["n_broken_shear"]


def test_results_file_contents(compression):
    summary, r = compression
    required = {"young_modulus", "peak_stress", "strain_at_peak", "n_particles", "n_bonds",
                "n_bonds_broken", "n_broken_tension", "n_broken_shear", "steps", "wall_time_s",
                "energy_balance_error"}
    assert required <= set(summary)
    s = r.series
    for key in ("strain", "stress", "lateral_strain", "volumetric_strain", "n_contacts",
                "n_bonds_intact", "n_broken_tension", "n_broken_shear", "coordination", "W",
                "E_n_bond", "E_s_bond", "E_n_contact", "E_s_contact", "E_kin_trans", "E_kin_rot",
                "D_friction", "D_damping", "D_broken", "balance_error", "inertial_number",
                "kinetic_elastic_ratio"):
        assert key in s and len(s[key]) == len(s["step"])
    assert len(r.breaks) == summary["n_bonds_broken"]
    assert r.snapshots and {"x", "radius", "v", "omega", "bonds", "bond_force",
                            "contacts", "contact_force"} <= set(r.snapshots[0])
    assert r.attrs["lmpdem_version"] and r.attrs["lammps_version"] == "20250722"
    # compression: the specimen expands laterally
    assert s["lateral_strain"][-1] > 0


def test_snapshot_forces_hold_the_recorded_elastic_energy(compression):
    """Bond and contact lists with forces: sum F_n^2 / 2K_n over each list equals the normal
    elastic energy the run recorded at that output (K_n = E_c 2R_A R_B/(R_A+R_B), one phase,
    15 GPa for every pair, plates included).  Tolerance 1e-9: the same numbers summed in
    another order."""
    summary, r = compression
    s = r.series
    seen_contacts = 0
    for snap in r.snapshots:
        row = int(np.nonzero(s["step"] == snap["attrs"]["step"])[0][0])
        radius = dict(zip(snap["id"], snap["radius"]))
        for pairs, force, key in ((snap["bonds"], snap["bond_force"], "E_n_bond"),
                                  (snap["contacts"], snap["contact_force"], "E_n_contact")):
            assert pairs.shape == (len(force), 2) and np.all(pairs[:, 0] < pairs[:, 1])
            ra = np.array([radius[i] for i in pairs[:, 0]])
            rb = np.array([radius[i] for i in pairs[:, 1]])
            kn = 15e9 * 2 * ra * rb / (ra + rb)
            energy = np.sum(force[:, 0] ** 2 / (2 * kn))
            assert energy == pytest.approx(s[key][row], rel=1e-9, abs=1e-30)
        assert np.all(snap["contact_force"][:, 0] > 0)             # contacts only push
        assert np.all(np.isin(snap["bond_state"], (1, 2)))          # intact or sliding
        seen_contacts += len(snap["contacts"])
    assert seen_contacts > 0, "the later snapshot has unbonded contacts"


def test_dump_is_read_by_mdanalysis(compression):
    import MDAnalysis as mda

    summary, r = compression
    dump = os.path.join(r.attrs["workdir"], "dump.lammpstrj")
    u = mda.Universe(dump, format="LAMMPSDUMP")
    assert u.atoms.n_atoms == summary["n_particles"]
    assert len(u.trajectory) >= 2


def test_plot_and_summary_cli(compression, tmp_path):
    summary, r = compression
    out = subprocess.run([sys.executable, "-m", "lmpdem.cli", "summary", summary["file"], "--json"],
                         capture_output=True, text=True, check=True)
    assert json.loads(out.stdout)["n_bonds_broken"] == summary["n_bonds_broken"]
    out = subprocess.run([sys.executable, "-m", "lmpdem.cli", "plot", summary["file"], "-o", str(tmp_path)],
                         capture_output=True, text=True, check=True)
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert {"stress_strain.png", "energies.png", "contacts.png", "cracks_0.png"} <= set(pngs)


SCENE = """
[specimen]
shape = "prism"
dimension = 2
width = 0.03
height = 0.03
[plates]
thickness = 2e-3
[grading]
d_min = 1e-3
d50 = 2e-3
d_max = 4e-3
[loading]
mode = "compression"
strain_rate = 0.05
final_strain = 0.004
[output]
every = 50
progress = false
"""


def test_killed_run_leaves_readable_file(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text(SCENE)
    out = tmp_path / "s.h5"
    p = subprocess.Popen([sys.executable, "-m", "lmpdem.cli", "run", str(scene), "-o", str(out)],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=tmp_path)
    t0 = time.time()
    try:
        while time.time() - t0 < 300:
            time.sleep(2)
            if out.exists():
                try:
                    if len(reader.read(out).series.get("step", [])) >= 20:
                        break
                except Exception:
                    pass
        assert p.poll() is None, "the run ended before it could be killed"
        p.send_signal(signal.SIGKILL)
        p.wait()
    finally:
        if p.poll() is None:
            p.kill()
    r = reader.read(out)
    n = len(r.series["step"])
    assert n >= 20 and np.all(np.diff(r.series["step"]) > 0)
    assert summary(out)["complete"] is False


def test_bad_scene_refused_before_anything_runs(tmp_path):
    for bad, key in (('[loading]\nmode = "shear"\n', "loading.mode"),
                     ('[grading]\nd_mx = 1\n', "grading.d_mx"),
                     ('[grading]\nvolume_ratio = "high"\n', "grading.volume_ratio"),
                     ('[grading]\nvolume_ratio = 2.0\n', "grading.volume_ratio")):
        scene = tmp_path / "bad.toml"
        scene.write_text('[specimen]\npreset = "compression"\ndimension = 2\n' + bad)
        out = subprocess.run([sys.executable, "-m", "lmpdem.cli", "run", str(scene), "-o",
                              str(tmp_path / "bad.h5")], capture_output=True, text=True)
        assert out.returncode == 2 and key in out.stderr, out.stderr
        assert not (tmp_path / "bad.h5").exists()


def test_the_api_refuses_an_existing_results_file_as_the_cli_does(tmp_path):
    """test.run(path) on an existing file is refused (naming overwrite=True) before anything
    runs, and the file is untouched; overwrite=True replaces it."""
    sp = build_specimen(small_spec("compression"))
    loading = UniaxialLoading("compression", strain_rate=1.0, final_strain=2e-4)
    test = UniaxialTest(sp, loading, Numerics(damping=0.08), RunOutput(progress=False, every=50))
    path = tmp_path / "kept.h5"
    path.write_bytes(b"a result of last week")
    with pytest.raises(ParameterError, match="overwrite=True"):
        test.run(path)
    assert path.read_bytes() == b"a result of last week" and not path.with_suffix(".run").exists()
    assert test.run(path, overwrite=True)["complete"]


def test_a_run_builds_its_deck_once_with_one_set_of_laws(tmp_path, monkeypatch):
    """The deck whose hash the file records is the one the run executes, checkpoints and their
    reloads included (a reload selects the resumed lines by tag), with the test's law objects."""
    import hashlib

    from lmpdem.engine import deck as deckmod
    from lmpdem.engine import laws
    from lmpdem.engine.simulation import Simulation
    from lmpdem.run import uniaxial

    sp = build_specimen(small_spec())   # a packing settles in a simulation of its own
    builds, picks, reloads = [], [], []
    reload = Simulation._do_reload
    monkeypatch.setattr(Simulation, "_do_reload", lambda self: reloads.append(1) or reload(self))
    build, pick = deckmod.build, laws.pick
    monkeypatch.setattr(deckmod, "build", lambda *a, **k: builds.append(1) or build(*a, **k))
    monkeypatch.setattr(deckmod, "pick", lambda *a: picks.append(1) or pick(*a))
    monkeypatch.setattr(uniaxial, "pick", lambda *a: picks.append(1) or pick(*a))
    test = UniaxialTest(sp, UniaxialLoading("compression", 1.0, 3e-4), Numerics(damping=0.08),
                        RunOutput(progress=False, every=100, checkpoint_every=400))
    test.run(tmp_path / "c.h5")
    assert len(reloads) >= 2, "the run went on from its checkpoints"
    assert len(builds) == 1 and len(picks) == 1
    assert reader.read(tmp_path / "c.h5").attrs["deck_sha256"] == hashlib.sha256(test.deck().text().encode()).hexdigest()
    assert len(builds) == 1
