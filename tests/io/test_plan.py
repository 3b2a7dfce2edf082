"""`lmpdem plan`: estimates without packing, in seconds even for the paper's 3D specimen."""
import json
import subprocess
import sys
import time

import pytest

from helpers import ROOT
from lmpdem.io import scenefile
from lmpdem.io.plan import plan


def test_plan_of_the_paper_3d_specimen_is_fast():
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "lmpdem.cli", "plan", str(ROOT / "inputs" / "compression_3d.toml"),
                          "--json"], capture_output=True, text=True, check=True)
    assert time.perf_counter() - t0 < 20
    d = json.loads(out.stdout)
    assert d["dimension"] == 3 and 100_000 < d["expected_particles"] < 200_000
    assert d["steps"] > 0 and d["memory_MB"] > 0 and d["wall_time_h_1core"] > 0


def test_plan_matches_a_packed_specimen(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text('[specimen]\nshape = "prism"\ndimension = 2\nwidth = 0.03\nheight = 0.03\n'
                     '[plates]\nthickness = 2e-3\n[grading]\nd_min = 1e-3\nd50 = 2e-3\nd_max = 4e-3\n')
    spec = scenefile.load(scene)
    p = plan(spec)
    test = spec.uniaxial_test()
    sp = test.specimen
    assert abs(p["expected_particles"] - sp.scene.n_particles) <= 2
    assert abs(p["expected_bonds"] - sp.scene.n_bonds) < 0.25 * sp.scene.n_bonds
    # the estimate is a safe (smaller) time step than the one of the packed network
    assert p["timestep_s"] <= test.model.timestep


@pytest.mark.parametrize("path", sorted((ROOT / "inputs").glob("*.toml")), ids=lambda p: p.name)
def test_every_named_scene_file_is_valid(path):
    spec = scenefile.load(path)
    if spec.is_specimen:
        assert plan(spec)["expected_particles"] > 0
    else:
        scene, model, stages, outputs = spec.program()
        assert scene.n_particles > 0 and stages
