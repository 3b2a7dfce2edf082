"""Specimen outlines: the dog-bone profile of van Vliet & van Mier, presets, LAMMPS regions."""
import math

import numpy as np
import pytest

from lmpdem import Outline, ParameterError, named_outline


def test_dogbone_profile():
    o = named_outline("tension", 2)
    assert (o.width, o.height) == (0.1, 0.15)
    assert o.min_width == pytest.approx(0.06, rel=1e-12)          # 0.6 D at mid-height
    assert o.width_at(0.0) == pytest.approx(0.1)                   # straight ends
    assert o.width_at(0.025) == pytest.approx(0.1, abs=1e-12)      # arc starts 0.25 D from the end
    # on the arc: circle of radius 0.725 D centred 0.525 D outside each side
    h = 0.05
    inset = math.sqrt(0.0725**2 - (h - 0.075) ** 2) - 0.0525
    assert o.half_narrowing(h) == pytest.approx(inset, rel=1e-12)
    # area: full rectangle minus two circular segments (chord D, radius 0.725 D)
    theta = 2 * math.asin(0.05 / 0.0725)
    seg = 0.5 * 0.0725**2 * (theta - math.sin(theta))
    assert o.measure() == pytest.approx(0.1 * 0.15 - 2 * seg, rel=1e-12)
    # Monte Carlo area agrees with the closed form
    rng = np.random.default_rng(0)
    p = np.column_stack([rng.random(200000) * 0.1, rng.random(200000) * 0.15, np.zeros(200000)])
    assert o.contains(p).mean() * 0.015 == pytest.approx(o.measure(), rel=0.01)


def test_geometrically_similar_tension_specimens():
    for scale, h in ((0.5, 0.075), (1, 0.15), (2, 0.3), (4, 0.6)):
        o = named_outline("tension", 2, scale)
        assert o.height == pytest.approx(h) and o.height == pytest.approx(1.5 * o.width)


def test_presets_and_errors():
    o = named_outline("compression", 3)
    assert (o.width, o.height, o.depth, o.shape) == (0.1, 0.1, 0.1, "prism")
    with pytest.raises(ParameterError, match="unknown specimen preset 'bending'"):
        named_outline("bending", 2)
    with pytest.raises(ParameterError, match="specimen.shape"):
        Outline("cylinder")
    with pytest.raises(ParameterError, match="1.5 x width"):
        Outline("dogbone", 0.1, 0.1)


def test_region_commands_dogbone_3d():
    cmds = named_outline("tension", 3).region_commands("o")
    assert cmds[-1] == "region o intersect 3 o_box o_l o_r"
    assert any("cylinder y" in c and "side out" in c for c in cmds)
