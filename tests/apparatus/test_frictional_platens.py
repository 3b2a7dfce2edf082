"""Frictional platens (plates.friction of plates.model = "wall"): mu_p = 0 is the smooth wall
bit for bit; with friction the energy balance still closes through failure, a checkpointed run
resumes bit for bit, the exported deck run by lmp gives the API run's curve, the YADE script
carries the friction angle, and what cannot be done is refused naming the key."""
import math

import numpy as np
import pytest

from helpers import ROOT, interrupt, lmp_reproduces, small_spec
from lmpdem import (Numerics, ParameterError, Plates, RunOutput, UniaxialLoading, UniaxialTest,
                    build_specimen, read_results)
from lmpdem.io import compose, scenefile
from lmpdem.io.yade_script import write_yade

LOADING = UniaxialLoading("compression", 1.0, 0.012, 0.5)
SMOOTH_KEYS = ("step", "strain", "stress", "W", "E_wall", "E_elastic", "D_friction", "D_damping",
               "D_broken", "balance_error", "lateral_strain", "n_contacts")


def wall_test(friction=None, output=RunOutput(progress=False)):
    """The small 2D prism between platens: plates.friction left out (None) or set."""
    plates = Plates("wall", 2e-3) if friction is None else Plates("wall", 2e-3, friction)
    return UniaxialTest(build_specimen(small_spec(plates=plates)), LOADING, Numerics(damping=0.08), output)


def series(test, path):
    """(summary, results) of running ``test`` into ``path``."""
    return test.run(path), read_results(path)


#: a checkpoint every 3000 steps (the run goes on from each restart file, as a resumed run would)
CHECKPOINTS = RunOutput(progress=False, checkpoint_every=3000, every=300)


@pytest.fixture(scope="module")
def smooth(tmp_path_factory):
    return series(wall_test(), tmp_path_factory.mktemp("smooth") / "smooth.h5")


@pytest.fixture(scope="module")
def rough(tmp_path_factory):
    return series(wall_test(0.3, CHECKPOINTS), tmp_path_factory.mktemp("rough") / "rough.h5")


def test_no_friction_is_the_smooth_wall_bit_for_bit(tmp_path, smooth):
    zero = wall_test(0.0)
    deck = wall_test().deck()
    platens = [c for c in deck.commands if "lmpdem/platen" in c]
    assert len(platens) == 2 and not any("friction" in c for c in platens)
    assert zero.deck().text() == deck.text()
    a, b = smooth[1].series, series(zero, tmp_path / "zero.h5")[1].series
    for key in SMOOTH_KEYS:
        assert np.array_equal(a[key], b[key], equal_nan=True), key


def test_friction_closes_the_energy_balance_and_confines_the_ends(smooth, rough):
    (smooth_summary, smooth), (summary, rough) = smooth, rough
    s = rough.series
    assert summary["stop_reason"].startswith("stress below") and summary["n_bonds_broken"] > 20
    assert np.nanmax(s["balance_error"]) < 1e-3, np.nanmax(s["balance_error"])
    # the platens' slip joins D_friction, their tangential springs E_wall
    assert s["D_friction"][-1] > 2 * smooth.series["D_friction"][-1]
    assert np.max(s["E_wall"]) > np.max(smooth.series["E_wall"])
    # the grains at the ends cannot spread: a stronger specimen
    assert summary["peak_stress"] > 1.2 * smooth_summary["peak_stress"]


def test_an_interrupted_run_resumes_bit_for_bit(tmp_path, rough):
    """The tangential forces (per-atom history) and the dissipation (the fix's restart record)
    come back from the checkpoint: the resumed run is the uninterrupted one."""
    part = wall_test(0.3, CHECKPOINTS)
    part.add_reporter(interrupt(CHECKPOINTS.every, 7500))
    with pytest.raises(KeyboardInterrupt):
        part.run(tmp_path / "part.h5")
    wall_test(0.3, CHECKPOINTS).run(tmp_path / "part.h5", resume=True)
    full, resumed = rough[1], read_results(tmp_path / "part.h5")
    assert resumed.attrs["resumed_from_step"] == 6000
    for key in SMOOTH_KEYS:
        assert np.array_equal(full.series[key], resumed.series[key], equal_nan=True), key
    assert len(full.breaks) > 20 and np.array_equal(full.breaks, resumed.breaks)


def test_the_exported_deck_run_by_lmp_is_the_api_run(tmp_path):
    scene = ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml"
    sets = ["output.progress=false", "loading.final_strain=0.002", "loading.stop_fraction=0",
            "plates.model=wall", "plates.friction=0.3"]
    test = compose.uniaxial_test(scenefile.load(scene, sets))
    assert sum("lmpdem/platen" in c and " friction 0.3 0.2 " in c for c in test.deck().commands) == 2
    api = series(test, tmp_path / "api.h5")[1].series
    lmp_reproduces(test, scene, tmp_path / "lmp", api)


def test_yade_boxes_carry_the_friction_angle(tmp_path):
    """A platen rougher than the grains is refused: YADE's contact takes the smaller angle."""
    script, _ = write_yade(wall_test(0.3), tmp_path / "w.py")
    text = script.read_text()
    assert 'poisson=P["platen_poisson"], frictionAngle=P["platen_friction"]' in text
    assert f"'platen_friction': {math.atan(0.3)!r}" in text and "'platen_poisson': 1.0" in text
    with pytest.raises(ParameterError, match=r"plates.friction = 0.7 is above the grains' tan\(mu\) = 0.57"):
        write_yade(wall_test(0.7), tmp_path / "r.py")
    assert not (tmp_path / "r.py").exists()


def test_bad_friction_is_refused_naming_the_key():
    with pytest.raises(ParameterError, match=r"plates.friction = -0.1 is outside the allowed range \[0, inf\)"):
        Plates("wall", friction=-0.1)
    with pytest.raises(ParameterError, match="plates.friction = 0.2 needs plates.model = 'wall': "
                                             "'grains' has no friction with the specimen"):
        Plates("grains", friction=0.2)
    with pytest.raises(ParameterError, match="plates.friction"):
        scenefile.load(ROOT / "inputs" / "compression_2d.toml", ["plates.friction=\"rough\""])
    assert Plates("rigid", friction=0.0).apparatus.friction == 0.0
