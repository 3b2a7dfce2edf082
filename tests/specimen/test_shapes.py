"""The splitting disc and the notched beam: closed-form measures and sections, what lies inside,
the LAMMPS regions of their packing walls, the grip windows, the packing key of the older shapes
unchanged, and their keys refused where they do not belong."""
import math

import numpy as np
import pytest

from lmpdem import Outline, ParameterError, Plates, SpecimenSpec
from lmpdem.run.loading import Gauge
from lmpdem.specimen.shapes import in_windows


def monte_carlo_area(o, n=400_000):
    rng = np.random.default_rng(1)
    p = np.column_stack([rng.random(n) * o.width, rng.random(n) * o.height, np.zeros(n)])
    return o.contains(p).mean() * o.width * o.height


def test_a_disc_is_a_circle_of_diameter_width_and_its_gauge_gives_2F_over_pi_D_t():
    o = Outline("disc", 0.15, 0.15)
    assert o.measure() == pytest.approx(math.pi * 0.075**2, rel=1e-12)
    assert monte_carlo_area(o) == pytest.approx(o.measure(), rel=0.01)
    assert o.width_at(0.075) == pytest.approx(0.15) and o.width_at(0.075 + 0.045) == pytest.approx(0.12)
    assert o.strip == pytest.approx(0.15 / 12)
    assert Gauge.section(o, 0.002, "neck") == pytest.approx(math.pi * 0.15 * 0.002 / 2, rel=1e-12)
    assert Outline("disc", 0.05, 0.05, 0.02, 3).measure() == pytest.approx(math.pi * 0.025**2 * 0.02, rel=1e-12)
    assert o.region_commands("o") == ["region o cylinder z 0.075 0.075 0.075 -1.5 1.5 side in units box"]
    assert Outline("disc", 0.05, 0.05, 0.02, 3).region_commands("o") == [
        "region o cylinder y 0.025 0.025 0.025 0 0.02 side in units box"]
    w = o.windows()
    assert w["bottom"] == w["top"] == [(0.075 - 0.15 / 24, 0.075 + 0.15 / 24)]


def test_a_beam_has_its_notch_cut_out_and_its_gauge_gives_the_net_flexural_stress():
    o = Outline("beam", 0.32, 0.08, span=0.24, notch_depth=0.008, notch_width=0.003)
    assert o.measure() == pytest.approx(0.32 * 0.08 - 0.008 * 0.003, rel=1e-12)
    assert monte_carlo_area(o) == pytest.approx(o.measure(), rel=0.01)
    inside = o.contains(np.array([[0.16, 0.004, 0], [0.16, 0.009, 0], [0.1581, 0.004, 0], [0.1581, 0.004, 0]]),
                        np.array([0, 0, 0, 0.001]))
    assert list(inside) == [False, True, True, False], "in the notch, above it, beside it, too near it"
    assert Gauge.section(o, 0.002, "neck") == pytest.approx(2 * 0.002 * 0.072**2 / (3 * 0.24), rel=1e-12)
    cmds = o.region_commands("o")
    assert cmds[-1] == "region o intersect 2 o_box o_notch" and "side out" in cmds[1]
    assert o.mouth() == pytest.approx((0.1585, 0.1615))
    w = o.windows()
    assert w["bottom"] == [pytest.approx((0.035, 0.045)), pytest.approx((0.275, 0.285))]
    assert w["top"] == [pytest.approx((0.155, 0.165))]
    assert list(in_windows([0.04, 0.1, 0.28], w["bottom"])) == [True, False, True]
    assert Outline("beam", 0.32, 0.08).span_length == pytest.approx(0.24)


def test_the_older_shapes_pack_as_before():
    """Their packing key (``packing_fields``) has none of the new keys: cached packings stay valid."""
    for o in (Outline(), Outline("dogbone", 0.1, 0.15)):
        assert o.packing_fields() == {"shape": o.shape, "width": o.width, "height": o.height,
                                      "depth": o.depth, "dimension": o.dimension}
    assert "notch_depth" in Outline("beam", 0.32, 0.08, notch_depth=0.01).packing_fields()


@pytest.mark.parametrize("kw, word", [
    (dict(shape="disc", width=0.1, height=0.12), "a disc has height = width"),
    (dict(shape="prism", span=0.05), "specimen.span is a key of specimen.shape = 'beam'"),
    (dict(shape="prism", notch_depth=0.01), "specimen.notch_depth is a key"),
    (dict(shape="dogbone", width=0.1, height=0.15, strip_width=0.01), "specimen.strip_width is a key"),
    (dict(shape="beam", width=0.2, height=0.05, span=0.25), "specimen.span = 0.25"),
    (dict(shape="beam", width=0.2, height=0.05, notch_depth=0.03), "specimen.notch_depth = 0.03"),
    (dict(shape="beam", width=0.2, height=0.05, span=0.19, strip_width=0.02), "specimen.strip_width = 0.02"),
    (dict(shape="disc", width=0.1, height=0.1, strip_width=0.06), "specimen.strip_width = 0.06"),
])
def test_bad_shape_keys_are_refused_naming_the_key(kw, word):
    with pytest.raises(ParameterError, match=word):
        Outline(**kw)


def test_a_disc_or_beam_needs_plates_of_grains():
    with pytest.raises(ParameterError, match="gripped by strips of its grains"):
        SpecimenSpec(Outline("disc", 0.1, 0.1), plates=Plates("wall"))
