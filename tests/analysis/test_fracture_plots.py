"""The bending and splitting figures (lmpdem.analysis.fracture_plots) say what they show: load
in kN against CMOD and deflection in mm, the work of fracture of the drawn curve in the title,
the strain map's colours the cells' strains in %."""
import math

import matplotlib.image as mpimg
import numpy as np
import pytest

from lmpdem.analysis import fracture_plots
from lmpdem.run.strengths import work_of_fracture
from lmpdem.analysis.strain_field import strain_field


def bending_series():
    """A results file's series of a beam pressed by its pin: top reaction up, supports' down."""
    d = np.linspace(0, 1.2e-3, 300)
    load = np.where(d <= 2e-4, 5e3 * d / 2e-4, 5e3 * np.exp(-(d - 2e-4) / 1.5e-4))
    return {"force_top": load, "force_bottom": -load, "displacement": -d, "cmod": 1.5 * d}


def test_load_deflection_and_cmod_are_in_kn_and_mm_with_g_f_in_the_title(figures, tmp_path):
    s = bending_series()
    area = 0.072 * 0.05
    files = fracture_plots.bending_figures(s, area, tmp_path)
    assert [f.name for f in files] == ["load_deflection.png", "load_cmod.png"]
    g_f = work_of_fracture(-s["displacement"], s["force_top"], area)["G_F"]
    for name, xlabel in (("load_deflection.png", "deflection [mm]"), ("load_cmod.png", "CMOD [mm]")):
        ax = figures[name].axes[0]
        assert ax.get_xlabel() == xlabel and ax.get_ylabel() == "load [kN]"
        assert f"G_F = {g_f:.4g} N/m" in ax.get_title()
        line = ax.get_lines()[0]
        assert line.get_ydata().max() == pytest.approx(s["force_top"].max() / 1e3)   # kN
        assert line.get_xdata().max() == pytest.approx(1.2 * (1.5 if "cmod" in name else 1.0))   # mm
    assert "lower bound" not in figures["load_deflection.png"].axes[0].get_title()


def test_a_curve_that_stops_early_says_so(figures, tmp_path):
    s = {k: v[:120] for k, v in bending_series().items()}
    fracture_plots.bending_figures(s, 1e-3, tmp_path)
    assert "lower bound" in figures["load_deflection.png"].axes[0].get_title()


def test_the_strain_map_shows_each_cell_s_strain_in_percent(figures, tmp_path):
    X = np.random.default_rng(0).uniform(0, 0.04, (4000, 2))
    u = np.column_stack([1e-3 * X[:, 0] ** 2 / 0.04, np.zeros(len(X))])   # E_xx grows along x
    field = strain_field(X, X + u, 4e-3, origin=(0, 0))
    fracture_plots.strain_map_figure(field, tmp_path)
    fig = figures["strain_map.png"]
    mesh = fig.axes[0].collections[0]
    assert np.allclose(np.ma.filled(mesh.get_array(), np.nan).ravel(),
                       (field.component(0, 0).T * 100).ravel(), equal_nan=True)
    assert fig.axes[0].get_xlabel() == "x [mm]" and "E_xx [%]" in fig.axes[1].get_ylabel()
    assert "4 mm" in fig.axes[0].get_title()


def test_the_figures_are_written(tmp_path):
    s = bending_series()
    files = fracture_plots.bending_figures(s, 1e-3, tmp_path / "f")
    X = np.random.default_rng(1).uniform(0, 0.04, (2000, 2))
    files.append(fracture_plots.strain_map_figure(strain_field(X, 1.001 * X, 5e-3), tmp_path / "f"))
    for f in files:
        image = mpimg.imread(f)
        assert image.shape[0] > 300 and image.shape[1] > 400 and not math.isclose(image.std(), 0.0), f
