"""Cracks and damage: crack faces across broken pairs, the damage-zone width of a hand-built set
of broken bonds, the interactions that exist (YADE's count) in a hand-built frame."""
import numpy as np
import pytest

from lmpdem.analysis.damage import crack_faces, damage_zone_width, existing_interactions
from lmpdem.analysis.readers import Frame


def test_crack_faces_cross_the_broken_pair():
    xa = np.array([[0.0, 0.0], [0.0, 0.0]])
    xb = np.array([[0.003, 0.0], [0.0, 0.004]])
    contact = np.array([[0.001, 0.0], [0.0, 0.002]])
    faces = crack_faces(contact, xa, xb, np.array([1e-3, 2e-3]), np.array([2e-3, 2e-3]))
    np.testing.assert_allclose(faces[0], [[0.001, -1e-3], [0.001, 1e-3]], atol=1e-15)  # smaller radius
    np.testing.assert_allclose(faces[1], [[0.002, 0.002], [-0.002, 0.002]], atol=1e-15)


def broken_pairs():
    """A horizontal crack at y = 50 mm: pairs of 1 mm grains straddling it, their centres at
    49 and 51 mm, every 2 mm from x = 20 to 80 mm, one pair of 2 mm grains (48-52 mm) at x = 50
    mm; a stray broken pair at y = 80 mm; a second band of damage above the crack, detached
    from it (y 56-58 mm)."""
    xs = np.arange(0.02, 0.081, 0.002)
    xa = np.column_stack([xs, np.full(xs.size, 0.049)])
    xb = np.column_stack([xs, np.full(xs.size, 0.051)])
    ra = rb = np.full(xs.size, 1e-3)
    big = np.isclose(xs, 0.05)
    xa[big, 1], xb[big, 1], ra, rb = 0.048, 0.052, np.where(big, 2e-3, ra), np.where(big, 2e-3, rb)
    extra_a = np.array([[0.05, 0.079], [0.049, 0.0565]])
    extra_b = np.array([[0.05, 0.081], [0.051, 0.0575]])
    return (np.vstack([xa, extra_a]), np.vstack([xb, extra_b]),
            np.concatenate([ra, [1e-3, 0.5e-3]]), np.concatenate([rb, [1e-3, 0.5e-3]]))


def test_hand_built_broken_bonds_give_the_damage_zone_width():
    xa, xb, ra, rb = broken_pairs()
    # a vertical section at x = 30 mm, band 10 mm: the 1 mm pairs only, 48 to 52 mm
    zone = damage_zone_width(xa, xb, ra, rb, (0.03, 0.03), (0.03, 0.07), 0.01)
    assert zone["width"] == pytest.approx(4e-3) and zone["pairs"] == 5
    assert zone["lo"] == pytest.approx(0.018) and zone["contact_spread"] == pytest.approx(0, abs=1e-12)
    # at x = 50 mm the 2 mm pair widens it to 46-54 mm; the band above (56-58 mm) is apart
    zone = damage_zone_width(xa, xb, ra, rb, (0.05, 0.03), (0.05, 0.07), 0.01, x0=0.02)
    assert zone["width"] == pytest.approx(8e-3) and zone["pairs"] == 5
    # the stray pair at 80 mm lies in the section but not in the run holding the crack
    zone = damage_zone_width(xa, xb, ra, rb, (0.05, 0.03), (0.05, 0.09), 0.004, x0=0.02)
    assert zone["hi"] == pytest.approx(0.024)
    assert damage_zone_width(xa, xb, ra, rb, (0.0, 0.0), (0.01, 0.0), 0.002)["width"] == 0.0


@pytest.mark.parametrize("dim3", [False, True])
def test_existing_interactions_are_intact_bonds_and_touching_pairs(dim3):
    """A-B bonded and touching, A-D bonded but stretched apart, B-C touching unbonded, C-E a
    bond broken with the grains still overlapping (one contact), E-F parted after a break
    (none), two touching plate grains G-H (none: plate grains never interact): 2 intact bonds
    + 2 touching pairs."""
    r = np.full(8, 1e-3)
    x = np.array([[0.0, 0.0], [1.99e-3, 0.0], [3.98e-3, 0.0], [0.0, 2.1e-3], [5.9e-3, 0.0], [8.0e-3, 0.0],
                  [0.0, 9e-3], [1.9e-3, 9e-3]])
    intact = np.array([[0, 1], [3, 0]])
    f = Frame(step=0, time=0.0, strain=0.0, stress=0.0, ids=np.arange(1, 9), x=x, radius=r,
              role=np.array([0, 0, 0, 0, 0, 0, 2, 2]), depth=np.full(8, 0.5) if dim3 else None,
              pairs={"intact": (intact, np.zeros(2))})
    assert existing_interactions(f) == 4
