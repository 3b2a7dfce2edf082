"""The contact force network: segments between centres, extremes, force chains found on a
hand-built network and followed from frame to frame."""
import numpy as np
import pytest

from lmpdem.analysis.forces import chain_series, extremes, force_chains, network
from lmpdem.analysis.readers import Frame


def grid_network(n=9, spacing=2e-3):
    """Grains on an n x n grid; links to the right and up neighbours with weak forces, three
    vertical columns (x index 2, 4, 6) carrying strong compression, rising with k."""
    ij = np.array([(i, j) for j in range(n) for i in range(n)])
    x = ij * spacing
    pairs, force = [], []
    for a, (i, j) in enumerate(ij):
        if i + 1 < n:
            pairs.append((a, a + 1))
            force.append(1.0 if (i + j) % 2 else -0.5)
        if j + 1 < n:
            pairs.append((a, a + n))
            force.append({2: 30.0, 4: 50.0, 6: 40.0}.get(i, 2.0))
    return x, np.array(pairs), np.array(force)


def test_segments_and_extremes():
    x, pairs, f = grid_network()
    seg, fn = network(x, pairs, f)
    assert seg.shape == (len(pairs), 2, 2) and np.allclose(seg[0], [x[0], x[1]])
    assert extremes(fn) == {"max_compression_N": 50.0, "max_tension_N": 0.5}
    assert extremes(np.array([1.0, 2.0]))["max_tension_N"] == 0.0


def test_the_three_columns_are_the_chains_strongest_first():
    x, pairs, f = grid_network()
    chains = force_chains(x, pairs, f)
    assert len(chains) == 3
    columns = [set(np.unique(x[c, 0] / 2e-3).round().astype(int)) for c in chains]
    assert columns == [{4}, {2}, {6}] or columns == [{4}, {6}, {2}]
    assert all(len(c) == 9 for c in chains)                     # the whole height
    # tension chains: none strong enough to form (only single weak links)
    assert force_chains(x, pairs, f, sign=-1) == []


def test_chain_forces_followed_over_frames():
    x, pairs, f = grid_network()
    ids = np.arange(1, len(x) + 1)
    frames = []
    # loading to half and full force, then the strong links broken (gone from the lists)
    for k, (scale, keep) in enumerate(((0.5, f == f), (1.0, f == f), (1.0, f < 10))):
        fr = Frame(step=k, time=0.0, strain=-1e-3 * k, stress=0.0, ids=ids, x=x,
                   radius=np.full(len(x), 1e-3), role=np.zeros(len(x), int))
        fr.pairs["bonds"] = (pairs[keep], scale * f[keep])
        frames.append(fr)
    chains = force_chains(x, pairs, f)
    strain, forces = chain_series(frames, [ids[c] for c in chains])
    assert strain == pytest.approx([0, 1e-3, 2e-3])
    assert forces[:, 0] == pytest.approx([25.0, 50.0, 0.0])
