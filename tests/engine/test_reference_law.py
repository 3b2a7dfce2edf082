"""bond_law = 'bpm-python' on a packed specimen whose bonded pairs overlap (the demo's packing).

A settled V_I = 90 % packing bonds grains that overlap (r0 < R_A + R_B; on the demo the jump
K_n (R_A + R_B - r0) a break would hand to the pair style is 1.4 to 309 x the bond's tensile
strength).  The reference law keeps such a broken pair as a contact from r0 (bondcheck), so the
first breaks do not cascade: the stress follows the plugin's and the energy balance closes.
Before that change the first break (strain 4.3e-4) sent the stress to 101 MPa and the balance
error to 1.0 (docs/verification.md, "Reference law on overlapping packings")."""
import numpy as np
import pytest

from helpers import small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen
from lmpdem.run import reader

STRAIN = 8e-4   # past the first breaks (the first at 4.3e-4), about 8 000 steps
EVERY = 287     # the demo's output interval (a shorter one sees the start-up transient of both laws)
# the demo's loading: to half the peak on the softening branch (about 26 000 steps)
DEMO = dict(strain_rate=1.0, final_strain=0.012, stop_fraction=0.5)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("reference_law")
    sp = build_specimen(small_spec("compression"))
    out = {}
    for key, law, contact, loading in (
            ("plugin", "plugin", None, DEMO),
            # the whole demo with the reference bond law and its default contacts, the plugin's
            # (they book their friction: pair_style granular does not, so its balance cannot close)
            ("bpm-python", "bpm-python", None, DEMO),
            # granular contacts past the first breaks
            ("bpm-python/granular", "bpm-python", "granular", dict(strain_rate=1.0, final_strain=STRAIN))):
        test = UniaxialTest(sp, UniaxialLoading("compression", **loading),
                            Numerics(bond_law=law, contact_law=contact, damping=0.08),
                            RunOutput(progress=False, every=EVERY))
        s = test.run(tmp / f"{key.replace('/', '_')}.h5")
        out[key] = (s, reader.read(s["file"]).series)
    return out


def test_packing_has_overlapping_bonds(runs):
    sp = build_specimen(small_spec("compression"))
    sc = sp.scene
    b = sc.bonds
    overlap = sc.radii[b[:, 0]] + sc.radii[b[:, 1]] - np.linalg.norm(
        sc.positions[b[:, 0]] - sc.positions[b[:, 1]], axis=1)
    assert np.median(overlap / np.minimum(sc.radii[b[:, 0]], sc.radii[b[:, 1]])) > 0.01


def test_breaks_do_not_cascade(runs):
    (sa, a), (sb, b) = runs["plugin"], runs["bpm-python"]
    assert sa["stop_reason"] == sb["stop_reason"] == "stress below 0.5 x peak"
    assert (b["n_broken_tension"][-1] + b["n_broken_shear"][-1]) >= 50     # it did fail
    assert abs(sb["peak_stress"] - sa["peak_stress"]) / sa["peak_stress"] < 0.1
    # a broken overlapping pair stays a contact from r0: counted as sliding, not handed over
    assert b["n_sliding"][-1] >= 1


def test_energy_balance_closes_to_the_stop_rule(runs):
    """Over the whole demo, through the final break cascade (before: 7.4e-3)."""
    assert runs["bpm-python"][0]["energy_balance_error"] < 1e-3


def test_energy_balance_closes_past_the_first_breaks_with_granular_contacts(runs):
    s, b = runs["bpm-python/granular"]
    assert (b["n_broken_tension"][-1] + b["n_broken_shear"][-1]) >= 1
    assert s["energy_balance_error"] < 1e-3


def test_plugin_contact_takes_over_a_touching_pair_broken_by_bpm():
    """A pair bonded at touching distance (r0 = R_A + R_B), compressed by 50 N and sheared until
    its bond breaks (BPM removes it one step after the check): the plugin contact (bpm-python's
    default) must carry the 50 N from the next step on.  Its bond-free copy of the neighbour list
    used to miss BPM's in-place removal of the pair's special bits (it was rebuilt only after a
    list build or a removal by lmpdem's own bond style), so no contact force came back at all
    until the next list build (docs/verification.md)."""
    from lmpdem.engine.laws import BOND_LAWS
    from lmpdem.verify import two_spheres as ts

    assert BOND_LAWS["bpm-python"].default_contact == "plugin"
    rec, ev, _, _ = ts._shear_break("bpm-python", 50.0, extra_after=20)
    assert ev and ev[0].mode == "shear"
    step, fn = rec.col("step"), rec.col("fn")
    # step + 1: BPM breaks the bond in its force call, after the pair style skipped the pair
    after = step >= ev[0].step + 2
    assert after.sum() >= 15
    assert np.all(np.abs(fn[after] - 50.0) < 1e-6 * 50.0)
    assert np.all(rec.col("bonded")[after] == 0)
