"""Ghost reach and neighbour collections: every bond and every contact candidate is within the
reach of both of its grains' collections, small grains reach less far than large ones."""
import numpy as np
import pytest

from lmpdem.engine import ghosts

SKIN = 1e-4


def grains(seed=3, n=400, rmin=0.5e-3, rmax=6e-3):
    rng = np.random.default_rng(seed)
    radii = np.exp(rng.uniform(np.log(rmin), np.log(rmax), n))
    radii[:2] = rmin, rmax
    positions = rng.uniform(0, 0.05, (n, 3))
    return positions, radii


def reaches(before, after):
    """Collection bounds (diameters) and the reach of each collection from the commands."""
    words = next(c for c in before if "collection/interval" in c).split()
    k = words.index("collection/interval")
    bounds = np.array([float(w) for w in words[k + 2:k + 2 + int(words[k + 1])]])
    cut = after[0].split()[1:]
    reach = np.array([float(cut[i + 2]) for i in range(0, len(cut), 3)])
    assert [int(cut[i + 1]) for i in range(0, len(cut), 3)] == list(range(1, len(bounds) + 1))
    return bounds, reach


def test_bounds_double_and_hold_every_grain():
    _, radii = grains()
    b = ghosts.collection_bounds(radii)
    assert b[0] == pytest.approx(2e-3) and np.allclose(b[1:-1] / b[:-2], 2.0)
    assert 2 * radii.max() <= b[-1] < 2 * radii.max() * (1 + 1e-5) and len(b) == 4   # 1-12 mm


@pytest.mark.parametrize("stretch", [1.0, 1.8])
def test_every_bond_and_contact_is_within_reach_of_both_grains(stretch):
    """Bonds up to `stretch` (R_A + R_B) long; contacts up to R_i + R_j + skin."""
    positions, radii = grains()
    rng = np.random.default_rng(7)
    bonds = rng.permutation(len(radii)).reshape(-1, 2)     # each grain in one bond
    # place each bond's second grain at the bond's length from the first, in a random direction
    u = rng.normal(size=(len(bonds), 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    r = stretch * (radii[bonds[:, 0]] + radii[bonds[:, 1]])
    positions[bonds[:, 1]] = positions[bonds[:, 0]] + r[:, None] * u
    before, after = ghosts.commands(positions, radii, bonds, SKIN, fixed_radii=True)
    bounds, reach = reaches(before, after)
    which = np.searchsorted(bounds, 2 * radii)
    lengths = np.linalg.norm(positions[bonds[:, 1]] - positions[bonds[:, 0]], axis=1)
    for end in (0, 1):
        assert np.all(reach[which[bonds[:, end]]] >= lengths + SKIN)
    # a contact candidate of any grain with the largest one
    assert np.all(reach[which] >= radii + radii.max() + SKIN)
    # small grains reach less far (with touching bonds: 1.1 (1 + 6) mm + skin against 1.1 x 12 mm)
    assert reach[0] < (0.7 if stretch == 1.0 else 1.0) * reach[-1]


def test_one_reach_when_radii_grow_or_barely_differ():
    positions, radii = grains()
    bonds = np.array([[0, 1]])
    positions[1] = positions[0] + [0.0, 0.0, 1.5 * (radii[0] + radii[1])]
    for r, fixed in ((radii, False), (np.full_like(radii, 1e-3) * (1 + 0.9 * (radii > 1e-3)), True)):
        before, after = ghosts.commands(positions, r, bonds, SKIN, fixed_radii=fixed)
        assert after == [] and before[1].endswith(" bin") and before[0].startswith("comm_modify vel yes cutoff")
        cutoff = float(before[0].split()[-1])
        assert cutoff >= 1.1 * max(2 * r.max(), np.linalg.norm(positions[1] - positions[0])) + SKIN - 1e-15
