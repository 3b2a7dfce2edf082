"""The figures say what they show: every curve in its legend, positions in labelled mm axes, a
scale for the force network's line widths, a zoom that crops to the vortex."""
from types import SimpleNamespace

import numpy as np
import pytest

from lmpdem.analysis import maps, plots


def test_the_contacts_legend_lists_every_curve_and_crack_maps_are_in_mm(tension_run, tmp_path, figures):
    plots.plot_all(tension_run, tmp_path)
    fig = figures["contacts.png"]
    drawn = [ln.get_label() for ax in fig.axes for ln in ax.get_lines()]
    shown = [t.get_text() for t in fig.axes[-1].get_legend().get_texts()]
    assert shown == drawn and "coordination number" in shown and len(shown) == 4
    crack = figures["cracks_0.png"].axes[0]
    assert crack.get_xlabel() == "x [mm]" and "[mm]" in crack.get_ylabel()
    assert crack.get_xlim()[1] > 10           # mm, not metres


def test_force_widths_have_a_scale_and_the_vortex_zoom_crops(figures, tmp_path):
    x = np.stack(np.meshgrid(np.linspace(0, 0.03, 15), np.linspace(0, 0.03, 15)), -1).reshape(-1, 2)
    frame = SimpleNamespace(x=x, radius=np.full(len(x), 1e-3), strain=1e-3, window_steps=500)
    seg = np.stack([x[:-1], x[1:]], 1)
    maps.force_map([frame], [(seg, np.linspace(-50, 100, len(seg)))], tmp_path / "f.png", 1.0)
    legend = figures["f.png"].axes[0].get_legend()
    assert [t.get_text() for t in legend.get_texts()] == ["100 N", "50 N", "25 N"]
    vortex = {"centre": np.array([0.015, 0.015]), "diameter": 0.004, "rotation": 0.1}
    du = np.stack([-(x[:, 1] - 0.015), x[:, 0] - 0.015], 1) * 1e-3
    maps.fluctuation_map(frame, x, du, [vortex], tmp_path / "v.png", 1.0, 2e-3)
    zoom = figures["v.png"].axes[1]
    # 1.5 x the vortex's circle (radius 2 mm) around its centre (it was 1.5 x its diameter)
    assert zoom.get_xlim() == pytest.approx((12, 18)) and zoom.get_ylim() == pytest.approx((12, 18))
    assert zoom.get_xlabel() == "x [mm]"
