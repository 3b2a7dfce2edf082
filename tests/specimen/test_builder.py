"""Specimens: reproducible packing, V_I, stress-free bonding, plates, phases, bad input."""
import numpy as np
import pytest

from helpers import small_spec
from lmpdem import GradingCurve, Numerics, Outline, PackingSettings, ParameterError, PhaseModel, Simulation, SpecimenSpec, Stage, build_specimen
from lmpdem.engine.laws import BOND_TALLY


@pytest.fixture(scope="module")
def specimen():
    return build_specimen(small_spec())


def test_same_seed_same_packing_bit_for_bit():
    fresh = PackingSettings(cache=False)
    a = build_specimen(small_spec(packing=fresh))
    b = build_specimen(small_spec(packing=fresh))
    assert np.array_equal(a.scene.positions, b.scene.positions)
    assert np.array_equal(a.scene.bonds, b.scene.bonds)
    c = build_specimen(small_spec())  # the second call with the cache reads it back
    d = build_specimen(small_spec())
    assert d.packing.cached and np.array_equal(c.scene.positions, d.scene.positions)


def test_volume_ratio_and_settling(specimen):
    assert abs(specimen.stats["volume_ratio"] - 0.90) < 0.01
    assert specimen.stats["unbalanced_force"] < 1e-3
    assert specimen.spec.outline.contains(specimen.scene.positions).all()


def test_stress_free_after_bonding(specimen):
    sc = specimen.scene
    with Simulation.of(sc, Numerics(), [Stage(0)], commands=["compute fb all bond/local b1 b2"]) as sim:
        sim.run()
        f = sim.engine.local_array("fb")
        tally = sim.engine.global_vector(BOND_TALLY)
    t_r2 = 25e6 * sc.radii.min() ** 2
    assert len(f) == sc.n_bonds
    assert np.max(np.abs(f)) < 1e-6 * t_r2
    assert tally[0] + tally[1] < 1e-12


def test_plates_are_the_layers_at_the_faces(specimen):
    sc, o = specimen.scene, specimen.spec.outline
    h = sc.positions[:, o.axis]
    t = specimen.spec.plate_t
    assert np.array_equal(sc.role == 1, h <= t) and np.array_equal(sc.role == 2, h >= o.height - t)
    # plates are bonded to the specimen (smooth glue), never to themselves
    r = sc.role[sc.bonds]
    assert not np.any((r[:, 0] > 0) & (r[:, 1] > 0))
    assert np.any((r[:, 0] > 0) != (r[:, 1] > 0))
    assert np.all(sc.phase[sc.role > 0] == specimen.spec.phases.plate_phase)


def test_three_phase_assignment_and_contact_rules():
    pm = PhaseModel("three")
    assert pm.assign([0.5e-3, 0.999e-3, 1e-3, 1.5e-3, 2e-3, 8e-3]).tolist() == [2, 2, 1, 1, 0, 0]
    t = pm.interactions()
    itz, agg, cem, plate = 0, 1, 2, 3
    for other in (itz, agg, cem):
        assert t(itz, other).E_c == 5e9 and t(itz, other).tensile == 15e6 and t(itz, other).cohesion == 100e6
    assert t(agg, agg).E_c == 50e9 and t(cem, cem).E_c == 10e9
    mixed = t(agg, cem)
    assert mixed.E_c == pytest.approx(2 * 50e9 * 10e9 / 60e9) and mixed.tensile == 25e6
    assert t(agg, plate).nu_c == 0 and t(agg, plate).tan_mu == 0 and t(agg, plate).E_c == 50e9
    assert t(cem, plate).E_c == 10e9
    # stiffness proportion aggregate : cement : ITZ = 10 : 2 : 1
    assert (t(agg, agg).E_c / t(itz, agg).E_c, t(cem, cem).E_c / t(itz, agg).E_c) == (10, 2)


def test_three_phase_specimen_has_all_phases():
    sp = build_specimen(small_spec(phases="three", grading=GradingCurve(0.5e-3, 2e-3, 4e-3)))
    present = set(sp.scene.phase.tolist())
    assert present == {0, 1, 2, 3}
    d = 2 * sp.scene.radii[sp.scene.role == 0]
    ph = sp.scene.phase[sp.scene.role == 0]
    assert np.all((d >= 2e-3) == (ph == 0)) and np.all((d < 1e-3) == (ph == 2))


@pytest.mark.parametrize("kw, match", [
    ({"outline": Outline("prism", 0.03, 0.03, 0.03, 2), "grading": GradingCurve(1e-3, 2e-3, 12e-3)},
     "smaller than 3 x grading.d_max"),
    ({"measure_2d": "volume"}, "specimen.measure_2d"),
])
def test_bad_specimen_input(kw, match):
    with pytest.raises(ParameterError, match=match):
        SpecimenSpec(**kw)


def test_unknown_phase_kind():
    with pytest.raises(ParameterError, match="phases.kind = 'two'"):
        PhaseModel("two")


def test_bond_range_bonds_neighbours_across_gaps_stress_free():
    """lambda = 1.3 bonds every pair with r <= 1.3 (R_A + R_B): more bonds than touching pairs,
    gaps included, and every bond starts at its rest length."""
    base = build_specimen(small_spec())
    wide = build_specimen(small_spec(bond_range=1.3))
    assert np.array_equal(base.scene.positions, wide.scene.positions)  # same packing
    assert wide.scene.n_bonds > 1.2 * base.scene.n_bonds
    x, r, b = wide.scene.positions, wide.scene.radii, wide.scene.bonds
    gap = np.linalg.norm(x[b[:, 0]] - x[b[:, 1]], axis=1) / (r[b[:, 0]] + r[b[:, 1]])
    assert gap.max() <= 1.3 and gap.max() > 1.2
    with Simulation.of(wide.scene, Numerics(), [Stage(0)], commands=["compute fb all bond/local b1 b2"]) as sim:
        sim.run()
        f = sim.engine.local_array("fb")
    assert len(f) == wide.scene.n_bonds and np.max(np.abs(f)) < 1e-6 * 25e6 * r.min() ** 2
    with pytest.raises(ParameterError, match="specimen.bond_range"):
        small_spec(bond_range=0.9)
