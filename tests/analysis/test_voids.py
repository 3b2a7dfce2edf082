"""Void ratio by rasterising: regular packings give their known void ratios, the rolling-disc
envelope fills the cusps between two touching discs by the area geometry says, local windows
see the pores they hold."""
import math

import numpy as np
import pytest

from lmpdem.analysis.voids import local_void_ratio, rasterise, section_discs, void_ratio

D = 1e-3


def lattice(kind, n=30):
    """Centres of touching discs of diameter D, n x n, and the box of their repeat cells."""
    if kind == "square":
        g = (np.arange(n) + 0.5) * D
        return np.column_stack([a.ravel() for a in np.meshgrid(g, g)]), (0, n * D, 0, n * D)
    h = D * math.sqrt(3) / 2
    c = np.array([((i + 0.5 + 0.5 * (j % 2)) * D, (j + 0.5) * h) for j in range(n) for i in range(n)])
    return c, (D, (n - 1) * D, h, (n - 1) * h)     # inner rows/columns: whole repeat cells


@pytest.mark.parametrize("kind, exact", [("square", 4 / math.pi - 1),
                                         ("hexagonal", 2 * math.sqrt(3) / math.pi - 1)])
def test_regular_packing_gives_its_known_void_ratio(kind, exact):
    c, box = lattice(kind)
    rng = np.random.default_rng(7)
    for _ in range(3):
        shift = rng.uniform(0, D, 2)          # the lattice anywhere on the grid of cells
        cell = D / (20 * rng.uniform(1.0, 1.1))
        b = (box[0] + shift[0], box[1] + shift[0], box[2] + shift[1], box[3] + shift[1])
        e = void_ratio(c + shift, np.full(len(c), D / 2), cell, box=b)
        assert e == pytest.approx(exact, rel=0.01)


def touching_pair():
    """Two touching discs of radius r, a probe of 1.5 r, a box around them, and the void ratio
    of the two cusps the rolling disc closes (bench/analysis_accuracy.py measures the same)."""
    r, probe = 2e-3, 3e-3
    c = np.array([[-r, 0.0], [r, 0.0]])
    # the rolling disc rests on both discs with its centre at height h; each cusp it closes
    # is the triangle of the three centres less the three sectors
    h = math.sqrt((r + probe) ** 2 - r ** 2)
    alpha = math.atan2(h, r)
    cusp = r * h - r * r * alpha - 0.5 * probe ** 2 * (math.pi - 2 * alpha)
    box = (-2 * r - 2 * probe, 2 * r + 2 * probe, -r - 2 * probe, r + 2 * probe)
    return c, r, probe, box, 2 * cusp / (2 * math.pi * r * r)


def test_envelope_fills_the_cusps_of_two_touching_discs():
    c, r, probe, box, expected = touching_pair()
    e = void_ratio(c, np.full(2, r), r / 100, box=box, probe=probe)
    assert e == pytest.approx(expected, rel=0.03)
    # a single disc is convex: nothing to close
    assert void_ratio(c[:1], np.full(1, r), r / 100, box=box, probe=probe) == pytest.approx(0, abs=2e-3)


def test_local_windows_see_a_missing_disc():
    c, box = lattice("square", 20)
    keep = np.hypot(c[:, 0] - 10.5 * D, c[:, 1] - 10.5 * D) > 0.1 * D      # a pore in the middle
    ras = rasterise(c[keep], np.full(keep.sum(), D / 2), D / 80, box)
    xs, ys, e = local_void_ratio(ras, 5 * D, D)
    assert e.shape == (16, 16) and np.all(np.isfinite(e))
    # every window covers 5 x 5 lattice cells (400 x 400 raster cells); those over the pore
    # (centres within 2 D of it) hold 24 discs, the others 25 (disc area: as rasterised)
    disc = np.count_nonzero(ras.solid) / keep.sum()
    cells = 80 ** 2 * 25
    pore = e > e.min() * 1.01
    assert e[pore] == pytest.approx((cells - 24 * disc) / (24 * disc), rel=1e-9)
    assert e[~pore] == pytest.approx((cells - 25 * disc) / (25 * disc), rel=1e-9)
    gx, gy = np.meshgrid(xs, ys)
    assert pore.sum() == 25 and np.all(np.abs(gx[pore] - 10.5 * D) <= 2.01 * D) \
        and np.all(np.abs(gy[pore] - 10.5 * D) <= 2.01 * D)


def test_section_of_spheres_cuts_circles():
    x = np.zeros((3, 2))
    depth = np.array([0.0, 1e-3, 3e-3])
    centres, radii = section_discs(x, depth, np.full(3, 2e-3), plane=0.0)
    assert len(centres) == 2 and radii == pytest.approx([2e-3, math.sqrt(3) * 1e-3])
