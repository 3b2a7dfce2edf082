"""The named studies and user sweeps as data: every point's scene loads, shared points share a
results file, the rate is one constant, user errors name what is allowed (no LAMMPS run)."""
import subprocess
import sys

import pytest

from helpers import ROOT
from lmpdem import ParameterError
from lmpdem.studies import STUDIES, custom, study, tasks
from lmpdem.studies.definitions import RATE, parse_vary

DEMO = ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml"


@pytest.mark.parametrize("quick", [False, True])
def test_every_study_has_points_whose_scenes_load(quick, tmp_path):
    for name in STUDIES:
        s = study(name, quick)
        runs = tasks(s, tmp_path, seeds=2)          # loads and checks every point's scene
        assert len(runs) == 2 * len(s.points) and s.modes
        assert len({t.path for t in runs}) == len(runs), name
        assert all(t.path.parent == tmp_path / "points" for t in runs)
        assert [t.seed for t in runs] == [1] * len(s.points) + [2] * len(s.points)   # seed-major


def test_the_paper_list_of_values():
    def values(name, mode="compression"):
        return [p.value for p in study(name).points if p.mode == mode]

    assert values("density") == pytest.approx([75, 80, 85, 90, 95, 100, 125])
    assert values("density", "tension") == values("density")
    assert values("contact-modulus") == pytest.approx([1.5, 15, 30, 150])
    assert values("damping") == pytest.approx([0, 0.01, 0.05, 0.08, 0.1, 0.2])
    assert values("min-size") == pytest.approx([1, 0.5, 0.25])
    assert values("size-effect", "tension") == pytest.approx([75, 150, 300, 600])
    assert study("size-effect").modes == ["tension"] and study("strain-rate").modes == ["compression"]


def test_one_strain_rate_for_every_study_but_the_rate_study():
    for name in STUDIES:
        if name == "strain-rate":
            continue
        for p in study(name).points:
            assert f"loading.strain_rate={RATE[p.mode]:g}" in p.sets, (name, p)


def test_a_point_shared_by_studies_is_one_results_file(tmp_path):
    def path(name, mode, value):
        (t,) = [t for t in tasks(study(name), tmp_path) if t.point.mode == mode and t.point.value == value]
        return t.path

    base = path("density", "compression", 90)
    assert base == path("damping", "compression", 0.08) == path("contact-modulus", "compression", 15)
    assert base == path("min-size", "compression", 1) == path("strain-rate", "compression", RATE["compression"])
    assert path("size-effect", "tension", 150) == path("density", "tension", 90)
    assert path("energies", "compression", 0) == path("min-size", "compression", 0.5)
    assert base != path("density", "compression", 95)


def test_values_restrict_a_study_and_unknown_ones_are_named():
    s = study("size-effect").only([75, 150])
    assert [p.value for p in s.points] == [75, 150]
    with pytest.raises(ParameterError, match="its values: 75, 150, 300, 600"):
        study("size-effect").only([70])
    with pytest.raises(ParameterError, match="known studies: density, contact-modulus"):
        study("densty")


def test_vary_syntax_keys_and_values_are_checked():
    assert parse_vary("model.damping=0,0.1") == ("model.damping", [0, 0.1])
    assert parse_vary("plates.model=grains,rigid") == ("plates.model", ["grains", "rigid"])
    for bad in ("model.damping", "damping=0.1", "model.damping=", "a.b.c=1"):
        with pytest.raises(ParameterError, match="--vary expects section.key=v1,v2"):
            parse_vary(bad)
    with pytest.raises(ParameterError, match="unknown key 'model.dampin'; known keys: bond_law"):
        custom(str(DEMO), "model.dampin=0.1")
    with pytest.raises(ParameterError, match="model.damping"):
        custom(str(DEMO), "model.damping=0.1,2")
    s = custom(str(DEMO), "plates.model=grains,rigid")
    assert [p.label for p in s.points] == ["plates.model = grains", "plates.model = rigid"]
    assert not s.numeric and s.modes == ["compression"]


def lmpdem(*args):
    return subprocess.run([sys.executable, "-m", "lmpdem.cli", *args], capture_output=True, text=True)


def test_cli_user_errors_are_one_line(tmp_path):
    for args, what in ((["study", "nope", "-o", str(tmp_path)], "known studies: density"),
                       (["study", str(DEMO), "--vary", "model", "-o", str(tmp_path)], "--vary expects"),
                       (["study", str(DEMO), "-o", str(tmp_path)], "give --vary"),
                       (["study", "density", "--values", "x", "-o", str(tmp_path)], "--values expects"),
                       (["study", "density", "--seeds", "0", "-o", str(tmp_path)], "at least 1"),
                       (["study", str(DEMO), "--vary", "model.damping=0.1", "--quick", "-o", str(tmp_path)],
                        "named studies")):
        out = lmpdem(*args)
        assert out.returncode == 2, (args, out.stderr)
        assert what in out.stderr and len(out.stderr.strip().splitlines()) == 1, out.stderr
    assert not (tmp_path / "points").exists()
