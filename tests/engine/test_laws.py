"""The plugin against the Python-checked BPM path (the oracle) on a packed specimen.

With nu_c = 0 both laws are the same normal spring (K_n (r0 - r)) with the same exact criterion.
The packed specimen's radii are shrunk so that no bonded pair overlaps (r0 > R_A + R_B): a broken
pair then separates without a contact in both paths (BPM hands an overlapping pair to granular,
which pushes with K_n (R_A + R_B - r); the plugin keeps a contact from r0).  The stress-strain
curves agree to round-off up to the first break, the first break falls on the same step and the
peak agrees within 1 %.  (With nu_c > 0 the two tangential laws
differ by construction: BPM's shear follows from particle rotations relative to the bond, the
plugin's is YADE's incremental spring; docs/validation.md gives the measured difference.)
The plates are rigid here: free plate grains get Cundall damping on their lateral components,
which sit near f.v = 0, so round-off flips the damping's sign and the two paths part at 7.6e-8
before the first break (1.3e-9 with those grains undamped, 8.6e-9 with rigid plates)."""
import dataclasses

import numpy as np
import pytest

from helpers import small_spec
from lmpdem import Material, Numerics, PhaseModel, RunOutput, UniaxialLoading, UniaxialTest, build_specimen
from lmpdem.run import reader

RATE = 0.2  # slow enough that the one-step break delay of the Python check moves the peak < 1 %
pytestmark = pytest.mark.slow  # the Python check runs every step


def without_overlaps(sp):
    """Shrink every radius by half the deepest overlap with a bonded partner (plus 0.1 um)."""
    sc = sp.scene
    b = sc.bonds
    ov = sc.radii[b[:, 0]] + sc.radii[b[:, 1]] - np.linalg.norm(sc.positions[b[:, 0]] - sc.positions[b[:, 1]], axis=1)
    shrink = np.zeros(sc.n_particles)
    np.maximum.at(shrink, b[:, 0], 0.5 * ov + 1e-7)
    np.maximum.at(shrink, b[:, 1], 0.5 * ov + 1e-7)
    scene = dataclasses.replace(sc, radii=sc.radii - np.maximum(shrink, 0.0), interactions=sc.interactions)
    return dataclasses.replace(sp, scene=scene)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("laws")
    sp = without_overlaps(build_specimen(small_spec("tension", phases=PhaseModel("one", concrete=Material(nu_c=0.0)),
                                                    plate_model="rigid")))
    b = sp.scene.bonds
    gaps = np.linalg.norm(sp.scene.positions[b[:, 0]] - sp.scene.positions[b[:, 1]], axis=1) - \
        sp.scene.radii[b[:, 0]] - sp.scene.radii[b[:, 1]]
    assert gaps.min() > 0
    out = {}
    for law in ("plugin", "bpm-python"):
        test = UniaxialTest(sp, UniaxialLoading("tension", strain_rate=RATE, final_strain=3e-3,
                                                stop_fraction=0.2),
                            Numerics(bond_law=law, damping=0.1, check_every=1),
                            RunOutput(progress=False, every=5))
        s = test.run(tmp / f"{law}.h5")
        out[law] = (s, reader.read(s["file"]).series)
    return out


def test_same_curve_to_round_off_before_the_first_break(runs):
    a, b = runs["plugin"][1], runs["bpm-python"][1]
    broken_a = a["n_broken_tension"] + a["n_broken_shear"]
    broken_b = b["n_broken_tension"] + b["n_broken_shear"]
    first = min(np.argmax(broken_a > 0), np.argmax(broken_b > 0))
    assert first > 10
    assert np.array_equal(a["step"][:first], b["step"][:first])
    sa, sb = a["stress"][1:first], b["stress"][1:first]
    assert np.max(np.abs(sa - sb) / np.abs(sa)) < 1e-8
    assert a["step"][np.argmax(broken_a > 0)] == b["step"][np.argmax(broken_b > 0)]


def test_same_peak_within_one_percent(runs):
    pa, pb = runs["plugin"][0]["peak_stress"], runs["bpm-python"][0]["peak_stress"]
    assert abs(pb - pa) / pa < 0.01
