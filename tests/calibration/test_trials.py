"""The runs of one evaluation: which scene and overrides each standard test gets."""
from lmpdem.calibration.trials import TENSION_DAMPING, Trials
from lmpdem.io import scenefile
from lmpdem.studies.definitions import INPUTS, RATE

TARGETS = {"E": 30e9, "f_c": 43e6, "f_t": 4.5e6, "G_F": 120.0, "f_sp": 4e6}
PARAMS = {"E_c": 9e10, "T": 1e8, "C": 5.6e8}


def _specs(trials, params=PARAMS):
    return {p.mode: scenefile.load(p.scene_path, list(p.sets)) for p in trials.points(params)}


def test_each_target_brings_its_test(tmp_path):
    t = Trials(INPUTS / "compression_2d.toml", TARGETS, 2, tmp_path)
    assert t.tests == ["compression", "tension", "splitting", "bending"]
    assert Trials(INPUTS / "compression_2d.toml", {"E": 1e9}, 1, tmp_path).tests == ["compression"]


def test_compression_and_tension_are_the_scenes_specimen(tmp_path):
    t = Trials(INPUTS / "compression_2d.toml", TARGETS, 1, tmp_path, ["grading.volume_ratio=0.85"])
    s = _specs(t)
    c, te = s["compression"], s["tension"]
    assert c.values["specimen"]["preset"] == "compression" and te.values["specimen"]["preset"] == "tension"
    assert te.loading().mode == "tension" and c.loading().mode == "compression"
    assert te.model().damping == TENSION_DAMPING
    assert c.loading().strain_rate == RATE["compression"] and te.loading().strain_rate == RATE["tension"]
    # loaded past four times the targets' strain f / E
    assert c.loading().strain_limit >= 4 * 43e6 / 30e9 and abs(te.loading().strain_limit - 4 * 4.5e6 / 30e9) < 1e-7
    for spec in (c, te):
        full = spec.full()
        assert full["grading"]["volume_ratio"] == 0.85
        assert (full["material"]["E_c"], full["material"]["tensile"], full["material"]["cohesion"]) == (9e10, 1e8, 5.6e8)


def test_disc_and_beam_are_made_of_the_scenes_concrete(tmp_path):
    sets = ["grading.d_max=0.008", "material.friction_deg=40", "specimen.bond_range=1.1",
            "output.depth_2d=0.0032", "packing.seed=7"]
    t = Trials(INPUTS / "compression_2d.toml", TARGETS, 1, tmp_path, sets)
    s = _specs(t)
    for test, template in (("splitting", "splitting_2d.toml"), ("bending", "bending_2d.toml")):
        p = next(p for p in t.points(PARAMS) if p.mode == test)
        assert p.scene_path == INPUTS / template
        full = s[test].full()
        assert full["grading"]["d_max"] == 0.008 and full["material"]["friction_deg"] == 40
        assert full["specimen"]["bond_range"] == 1.1 and full["output"]["depth_2d"] == 0.0032
        assert full["material"]["E_c"] == 9e10
        assert full["packing"]["seed"] == 1   # the seed is the evaluation's, not the scene's
    assert s["splitting"].full()["specimen"]["shape"] == "disc"
    assert s["bending"].full()["specimen"]["notch_depth"] > 0


def test_a_rate_of_the_users_is_kept(tmp_path):
    t = Trials(INPUTS / "compression_2d.toml", {"E": 30e9, "f_t": 4.5e6}, 1, tmp_path,
               ["loading.strain_rate=0.05"])
    s = _specs(t)
    assert s["compression"].loading().strain_rate == 0.05 == s["tension"].loading().strain_rate


def test_parameter_values_are_rounded_so_a_search_finds_its_files_again(tmp_path):
    t = Trials(INPUTS / "compression_2d.toml", {"E": 30e9}, 1, tmp_path)
    a = t.points({"E_c": 1.0 / 3.0 * 1e11})[0].sets
    b = t.points({"E_c": 1.0 / 3.0 * 1e11 * (1 + 1e-12)})[0].sets
    assert a == b and "material.E_c=3.33333e+10" in a
