"""Exported decks run by the wheel's real `lmp` binary reproduce the Python API run.

bpm-python keeps the exact criterion in Python: the pure-lmp deck equals the API run up to the
first break (it breaks nothing unless -var lmpdem_bpm_builtin 1), and run_exact.py, which needs
only the lammps module, reproduces the API run exactly (forces and break log, bit for bit)."""
import subprocess
import sys

import pytest
from helpers import ROOT, thermo

from lmpdem import Simulation
from lmpdem.engine import runtime

from lmpdem.io import compose, scenefile
from lmpdem.apparatus import APPARATUS
from lmpdem.io.export import export_deck
from lmpdem.engine.laws import BREAK_LOG



def frames(path):
    out = {}
    for fr in path.read_text().split("ITEM: TIMESTEP\n")[1:]:
        out[int(fr.split("\n", 1)[0])] = fr
    return out


def api_and_exports(tmp_path, scene_file, overrides):
    spec = scenefile.load(scene_file, overrides)
    scene, model, stages, outputs = compose.program(spec)
    with Simulation.of(scene, model, stages, workdir=tmp_path / "api", commands=outputs) as sim:
        sim.run()
        events = sim.break_events()
        deck = sim.deck
    names = ("lmp", "exact") if model.bond_law == "bpm-python" else ("lmp",)
    for name in names:
        export_deck(deck, tmp_path / name)
    lmp = runtime.lmp_executable()
    subprocess.run([str(lmp), "-in", "in.lmpdem", "-log", "none", "-screen", "none"],
                   cwd=tmp_path / "lmp", check=True)
    if "exact" in names:
        subprocess.run([sys.executable, "run_exact.py"], cwd=tmp_path / "exact", check=True)
    return events


CASES = [("two_spheres_tension.toml", []),
         ("cluster_tension.toml", ["cluster.steps=2500", "output.dump_every=25"])]


@pytest.mark.parametrize("scene_file, overrides", CASES)
def test_plugin_deck_run_by_lmp_equals_api(tmp_path, scene_file, overrides):
    """With the plugin the exact law runs inside LAMMPS: `lmp -in` gives the API run bit for bit."""
    events = api_and_exports(tmp_path, ROOT / "inputs" / scene_file, overrides + ["model.bond_law=plugin"])
    assert events, "the loading must break bonds"
    assert frames(tmp_path / "api" / "forces.dump") == frames(tmp_path / "lmp" / "forces.dump")
    assert (tmp_path / "api" / BREAK_LOG).read_text() == (tmp_path / "lmp" / BREAK_LOG).read_text()


@pytest.mark.parametrize("scene_file, overrides", CASES)
def test_bpm_python_deck_reproduces_api(tmp_path, scene_file, overrides):
    events = api_and_exports(tmp_path, ROOT / "inputs" / scene_file, overrides + ["model.bond_law=bpm-python"])
    assert events, "the loading must break bonds"
    first = min(e.step for e in events)
    api = frames(tmp_path / "api" / "forces.dump")
    lmp = frames(tmp_path / "lmp" / "forces.dump")
    exact = frames(tmp_path / "exact" / "forces.dump")
    assert api == exact
    assert (tmp_path / "api" / BREAK_LOG).read_text() == (tmp_path / "exact" / BREAK_LOG).read_text()
    # the Python check breaks a failing bond through BPM one step later (first + 1)
    before = [s for s in api if s <= first]
    after = [s for s in api if s > first]
    assert before and after
    assert all(api[s] == lmp[s] for s in before)
    assert any(api[s] != lmp[s] for s in after)


@pytest.mark.parametrize("apparatus", list(APPARATUS))
def test_a_uniaxial_deck_says_what_it_is_and_its_thermo_gives_the_apis_stress_and_strain(tmp_path, apparatus):
    """The header names the lmp that can load the plugin; lmp's thermo columns of stress and
    strain are the API run's series at the same steps, whichever apparatus loads the specimen."""
    scene = ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml"
    deck_matches_api(tmp_path, scene, ["output.progress=false", "loading.final_strain=0.0006",
                                       "loading.stop_fraction=0", f"plates.model={apparatus}"])


SHAPES = {"disc": 'shape = "disc"\nwidth = 0.03\nheight = 0.03\nstrip_width = 0.005',
          "beam": 'shape = "beam"\nwidth = 0.08\nheight = 0.02\nnotch_depth = 0.004\nnotch_width = 0.002'}


@pytest.mark.parametrize("shape", list(SHAPES))
def test_the_deck_of_a_splitting_disc_and_a_notched_beam_gives_the_apis_stress_and_strain(tmp_path, shape):
    scene = tmp_path / f"{shape}.toml"
    scene.write_text(f"[specimen]\n{SHAPES[shape]}\ndimension = 2\n[grading]\nd_min = 1e-3\nd50 = 1.5e-3\n"
                     "d_max = 3e-3\nvolume_ratio = 0.85\n[plates]\nthickness = 2e-3\n[loading]\nstrain_rate = 1.0\nfinal_strain = 3e-3\n")
    deck_matches_api(tmp_path, scene, ["output.progress=false"], breaks=True)


def deck_matches_api(tmp_path, scene, sets, breaks=False):
    import numpy as np

    from lmpdem.io.export import DECK_NAME

    spec = scenefile.load(scene, sets)
    test = compose.uniaxial_test(spec)
    test.run(tmp_path / "api.h5")
    series = __import__("lmpdem").read_results(tmp_path / "api.h5").series
    path, _ = export_deck(test.deck(), tmp_path / "lmp", [scene])
    text = path.read_text()
    head = text.split("\nunits ", 1)[0].splitlines()
    assert all(ln.startswith("#") for ln in head) and f"{runtime.lmp_executable()} -in {DECK_NAME}" in text
    subprocess.run([str(runtime.lmp_executable()), "-in", DECK_NAME, "-log", "log.lammps", "-screen", "none"],
                   cwd=path.parent, check=True)
    names, rows = thermo(path.parent / "log.lammps")
    table = dict(zip(names, rows.T))
    at = np.isin(table["Step"], series["step"])
    keep = np.isin(series["step"], table["Step"])
    assert at.sum() > 10 and at.sum() == keep.sum()
    np.testing.assert_allclose(table["v_lmpdem_stress_now"][at], series["stress"][keep], rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(table["v_lmpdem_strain_now"][at], series["strain"][keep], rtol=1e-12, atol=1e-18)
    if breaks:
        assert series["n_broken_tension"][-1] > 0, "the run breaks bonds (and lmp follows it there)"
