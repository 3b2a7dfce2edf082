"""Hard cases stay tested (docs/reliability.md): each on a small specimen, through failure where
it fails, with the energy balance within 2e-3 of W at every output, no NaN and no atom lost."""
import numpy as np
import pytest

from helpers import compression_sampling, small_spec
from lmpdem import (Hold, Material, Numerics, PhaseModel, Recipe, RunOutput, Simulation, Stage,
                    UniaxialLoading, UniaxialTest, build_specimen, read_results)

BALANCE = 2e-3

CASES = {
    "alpha 0 in tension": ("tension", {}, UniaxialLoading("tension", 1.0, 3e-3, 0.2), Numerics(damping=0.0)),
    "10 /s": ("compression", {}, UniaxialLoading("compression", 10.0, 0.012, 0.5), Numerics(damping=0.08)),
    "E_c 150 GPa": ("compression", {"phases": PhaseModel("one", concrete=Material(E_c=150e9))},
                    UniaxialLoading("compression", 1.0, 0.012, 0.5), Numerics(damping=0.08)),
    "fragments at 5 %": ("compression", {}, UniaxialLoading("compression", 4.0, 0.05), Numerics(damping=0.08)),
    "3D": ("compression", {"dimension": 3}, UniaxialLoading("compression", 1.0, 0.004, 0.5),
           Numerics(damping=0.08)),
}
SLOW = {"fragments at 5 %", "3D"}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in SLOW else n for n in CASES])
def test_hard_case_keeps_its_balance_and_its_atoms(tmp_path, name):
    mode, kw, loading, model = CASES[name]
    sp = build_specimen(small_spec(mode, **kw))
    out = compression_sampling(sp, loading, model, RunOutput(progress=False, snapshots=(0.0, 1.0)))
    test = UniaxialTest(sp, loading, model, out)
    summary = test.run(tmp_path / "r.h5")
    r = read_results(tmp_path / "r.h5")
    assert summary["complete"] and summary["n_bonds_broken"] > 10
    assert np.nanmax(r.series["balance_error"]) < BALANCE
    assert np.all(np.isfinite(r.series["stress"])) and np.all(np.isfinite(r.series["E_internal"]))
    # every atom still there, finite, near the specimen (fragments may fly, not escape)
    snap = r.snapshots[-1] if len(r.snapshots) > 1 else None
    assert snap is None or snap["x"].shape == (sp.scene.n_particles, 3)
    if snap is not None:
        size = max(sp.spec.outline.width, sp.spec.outline.height)
        assert np.all(np.isfinite(snap["x"])) and np.all(np.abs(snap["x"]) < 10 * size)


def test_a_heavily_overlapping_packing_stays_at_rest():
    """V_I = 1.25 (spheres overlap by design): bonded stress-free, held plates, 3 000 steps:
    no force builds up, nothing moves, nothing breaks."""
    sp = build_specimen(small_spec(recipe=Recipe(1.25)))
    sc = sp.scene
    b = sc.bonds
    overlap = sc.radii[b[:, 0]] + sc.radii[b[:, 1]] - np.linalg.norm(sc.positions[b[:, 0]] - sc.positions[b[:, 1]], axis=1)
    assert overlap.max() > 0.1 * sc.radii.min()            # the hard part: deep bonded overlaps
    stages = [Stage(3000, {"bottom": Hold("plate_bottom"), "top": Hold("plate_top")})]
    with Simulation.of(sc, Numerics(damping=0.08), stages, commands=["compute ke all ke"]) as sim:
        sim.run()
        ke = sim.engine.global_scalar("ke")
        x = sim.engine.atoms("x")
        state = sim.bond_state()
    assert ke < 1e-15 and np.max(np.abs(x - sc.positions)) < 1e-12
    assert state.n_tension + state.n_shear == 0 and state.E_n + state.E_s < 1e-15
