"""`lmpdem plan`: estimates without packing, in seconds even for the paper's 3D specimen."""
import json
import subprocess
import sys
import time

import pytest

from helpers import ROOT
from lmpdem.io import compose, scenefile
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
    test = compose.uniaxial_test(spec)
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
        scene, model, stages, outputs = compose.program(spec)
        assert scene.n_particles > 0 and stages


DEMO = ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml"


@pytest.mark.parametrize("sets, keys", [
    (["loading.strain_rate=1e-6"], ["loading.strain_rate", "h on one core"]),
    (["material.E_c=1e30"], ["material.E_c = 1e+30 Pa is outside the plausible range"]),
    (["material.density=1e-30"], ["material.density = 1e-30 kg/m^3 is outside", "planned steps"]),
    (["specimen.width=10", "specimen.height=10"], ["particles expected", "GB of memory", "specimen.width"]),
    (["material.density=1e-320"], ["inf planned steps"]),
], ids=["slow rate", "E_c", "density", "10 m", "density underflow"])
def test_plan_warns_beyond_the_documented_limits(sets, keys):
    from lmpdem.io.plan import limit_warnings

    assert limit_warnings(plan(scenefile.load(DEMO))) == []
    warnings = limit_warnings(plan(scenefile.load(DEMO, sets)))
    assert all("\n" not in w for w in warnings)
    for key in keys:
        assert any(key in w for w in warnings), (key, warnings)


def test_limits_on_a_synthetic_estimate():
    from lmpdem.io import plan as P

    ok = {"dimension": 3, "expected_particles": 1000, "memory_MB": 1.0, "steps": 1000,
          "wall_time_h_1core": 0.1, "timestep_s": 1e-7, "packing_file": "",
          "materials": {"aggregate": {"E_c": 50e9, "density": 2500.0}}}
    assert P.limit_warnings(ok) == []
    ram = P.machine_ram_bytes()
    assert ram > 2**28
    bad = dict(ok, expected_particles=P.MAX_PARTICLES + 1, steps=P.MAX_STEPS + 1,
               memory_MB=P.MAX_MEMORY_FRACTION * ram / 1e6 * 1.01, wall_time_h_1core=P.MAX_WALL_H * 2,
               materials={"aggregate": {"E_c": 50e9, "density": 2.5}}, packing_file="spheres.txt")
    w = P.limit_warnings(bad)
    assert len(w) == 5
    assert "aggregate.density" in w[0] and "specimen.depth" not in " ".join(w)
    assert all("import.file" in x for x in (w[1], w[2], w[4]))


def test_the_paper_s_own_2d_scenes_are_within_the_limits_and_its_3d_rate_is_not():
    """The limits refuse what nobody means to start (thousands of hours on one core), not the
    paper's named 2D cases; their planned steps still earn the run's own warning."""
    from lmpdem.io import scenefile
    from lmpdem.io.plan import MAX_STEPS, limit_warnings, plan
    from lmpdem.run.prechecks import MANY_STEPS

    assert MAX_STEPS > MANY_STEPS
    for name in ("compression_2d", "tension_2d", "compression_2d_three_phase", "cube_3d_30mm"):
        assert limit_warnings(plan(scenefile.load(ROOT / "inputs" / f"{name}.toml"))) == [], name
    found = limit_warnings(plan(scenefile.load(ROOT / "inputs" / "compression_3d.toml")))
    assert any("h on one core" in w and "loading.strain_rate" in w for w in found)


@pytest.mark.parametrize("key", ["packing.steps_per_stage=100000000000000000000",
                                 "packing.max_relax_steps=100000000000000000000",
                                 "packing.check_every=100000000000000000000",
                                 "packing.growth_per_stage=1.000000001",
                                 "packing.max_tries=1000000000000"])
def test_packing_settings_that_never_end_are_refused(key):
    from lmpdem import ParameterError
    from lmpdem.specimen.packing import PackingSettings

    name, value = key.split("=")
    with pytest.raises(ParameterError, match=name.replace(".", r"\.") + " = .* outside"):
        scenefile.load(DEMO, [key])
    with pytest.raises(ParameterError, match=name.replace(".", r"\.")):
        PackingSettings(**{name.split(".")[1]: float(value)})


def test_plan_counts_an_imported_packings_bonds_and_ends_at_the_stop_rule(tmp_path):
    """The bonds of an imported packing are counted, not estimated; with a stop rule the
    planned steps are those to its expected end (the demo stops near 1.4 x its peak strain),
    not to the final strain; the wall time is given in seconds and in hours."""
    from lmpdem.io.packing_files import write_text

    spec = scenefile.load(DEMO, ["output.progress=false"])
    test = compose.uniaxial_test(spec)
    write_text(tmp_path / "p.txt", test.specimen.scene.positions, test.specimen.scene.radii)
    imported = scenefile.load(DEMO, [f"import.file={tmp_path / 'p.txt'}"])
    p = plan(imported)
    assert p["expected_bonds"] == compose.uniaxial_test(imported).scene.n_bonds and p["bonds_basis"].startswith("counted")
    summary = test.run(tmp_path / "demo.h5")
    assert summary["stop_reason"].startswith("stress below")
    d = plan(spec)
    assert d["planned_strain"] < d["final_strain"]
    assert abs(d["planned_strain"] / abs(summary["final_strain"]) - 1) < 0.3, (d["planned_strain"], summary["final_strain"])
    assert summary["steps"] <= d["steps"]    # the planned time step is a safe (smaller) bound
    assert d["wall_time_s_1core"] == pytest.approx(3600 * d["wall_time_h_1core"])


def test_plan_counts_the_steps_of_a_cyclic_program(tmp_path):
    """A cyclic program is planned over its branches (each to its target and back), not as a
    monotonic run to the final strain: the planned strain is the strain the run's plate
    travels (a bound: an unloading is counted back to the strain its loading started from),
    and the planned steps are the run's at the planned (safe, smaller) time step."""
    import numpy as np

    from lmpdem import read_results

    scene = tmp_path / "c.toml"
    scene.write_text('[specimen]\nshape = "prism"\ndimension = 2\nwidth = 0.03\nheight = 0.03\n'
                     '[plates]\nthickness = 2e-3\n[grading]\nd_min = 1e-3\nd50 = 2e-3\nd_max = 4e-3\n'
                     '[model]\ndamping = 0.08\n[loading]\nmode = "compression"\nstrain_rate = 1.0\n'
                     'final_strain = 4e-3\ncycle_strains = [4e-4, 8e-4]\n[output]\nprogress = false\n')
    spec = scenefile.load(scene)
    p = plan(spec)
    assert p["planned_strain"] == pytest.approx(2 * (4e-4 + 8e-4)) and "cyclic" in p["planned_strain_basis"]
    test = compose.uniaxial_test(spec)
    summary = test.run(tmp_path / "c.h5")
    s = read_results(tmp_path / "c.h5").series
    travelled = np.abs(np.diff(s["strain"])).sum()
    assert summary["stop_reason"] == "last cycle"
    # each of the 4 branches ends at the first output at its target, and an unloading to zero
    # stress may end past zero strain: up to two outputs beyond its planned travel (the bound
    # of protocol.Cyclic.stages; measured 2.3e-5 over 2.4e-3, 6 outputs)
    per_output = test.loading.strain_rate * test.timestep.dt * test.every
    assert 0.95 * p["planned_strain"] < travelled <= p["planned_strain"] + 2 * 4 * per_output, travelled
    assert summary["steps"] <= p["steps"]
    at_run_dt = p["steps"] * p["timestep_s"] / test.timestep.dt
    assert summary["steps"] == pytest.approx(at_run_dt, rel=0.05), (summary["steps"], at_run_dt)
