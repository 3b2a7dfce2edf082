"""The Brazilian splitting test on a small disc: before the first bond breaks, the stress over a
central region (LAMMPS' per-atom stress of its grains over the region's area) matches the
elastic solution of a disc loaded on a diameter (Hondros; the point-load field of Frocht,
averaged over the same region: 0.891 and 0.964 of the centre values 2F/(pi D t) and
-6F/(pi D t) for a region of radius R/3), the first bonds break near the loaded diameter, and
the summary's splitting strength is the peak of 2F/(pi D t)."""
import numpy as np
import pytest

from lmpdem import (GradingCurve, Numerics, Outline, Plates, RunOutput, SpecimenSpec, UniaxialLoading,
                    UniaxialTest, build_specimen, read_results)
from lmpdem.run.observables import Observable

D = 0.06
REGION = D / 6   # radius R/3


class CentreStress(Observable):
    """The sum of the per-atom stress (pressure x volume) of the grains within REGION of the centre."""

    def __init__(self, scene):
        x, y = scene.positions[:, 0], scene.positions[:, 1]
        self.ids = np.flatnonzero(np.hypot(x - D / 2, y - D / 2) < REGION) + 1

    def commands(self):
        return [f"group centre id {' '.join(map(str, self.ids))}",
                "compute centre_s centre stress/atom NULL pair bond",
                "compute centre_sx centre reduce sum c_centre_s[1]",
                "compute centre_sy centre reduce sum c_centre_s[2]"]

    def read(self, sim, row):
        return {"centre_sx": sim.engine.global_scalar("centre_sx"),
                "centre_sy": sim.engine.global_scalar("centre_sy")}


def frocht_mean(radius, n=200_000):
    """The point-load elastic field of a disc of diameter D under unit load per unit depth,
    averaged over the central circle of ``radius``: (mean sigma_x, mean sigma_y), tension positive."""
    rng = np.random.default_rng(0)
    r, th = radius * np.sqrt(rng.random(n)), 2 * np.pi * rng.random(n)
    x, y, R = r * np.cos(th), r * np.sin(th), D / 2
    r1, r2 = x**2 + (R - y) ** 2, x**2 + (R + y) ** 2
    sx = -(2 / np.pi) * (x**2 * (R - y) / r1**2 + x**2 * (R + y) / r2**2 - 1 / D)
    sy = -(2 / np.pi) * ((R - y) ** 3 / r1**2 + (R + y) ** 3 / r2**2 - 1 / D)
    return sx.mean(), sy.mean()


@pytest.fixture(scope="module")
def splitting(tmp_path_factory):
    spec = SpecimenSpec(Outline("disc", D, D, dimension=2), GradingCurve(1e-3, 1.5e-3, 3e-3),
                        plates=Plates("grains", 1.5e-3))
    specimen = build_specimen(spec)
    test = UniaxialTest(specimen, UniaxialLoading("compression", 0.5, 4e-3, 0.3), Numerics(damping=0.08),
                        RunOutput(progress=False))
    centre = CentreStress(specimen.scene)
    test.add_observable(centre)
    path = tmp_path_factory.mktemp("splitting") / "s.h5"
    return specimen, centre, test.run(path), read_results(path)


def test_the_centre_stress_before_the_first_break_is_hondros(splitting):
    specimen, centre, summary, r = splitting
    s = r.series
    assert len(centre.ids) > 60, "a region of enough grains to average over"
    intact = (s["n_broken_tension"] + s["n_broken_shear"]) == 0
    force = np.abs(s["stress"]) * r.attrs["area"]   # the mean strip force [N]
    rows = intact & (force > 0.3 * force[intact].max())
    assert rows.sum() >= 5, "outputs under load before the first break"
    area = np.pi * REGION**2
    # per unit depth, as the plate force: sum(S) / (area x t) against F / t x the unit field
    sx, sy = frocht_mean(REGION)
    ratio_x = s["centre_sx"][rows] / area / (force[rows] * sx)
    ratio_y = s["centre_sy"][rows] / area / (force[rows] * sy)
    # measured over 293 outputs: sigma_x 0.99-1.14, sigma_y 0.92-0.96 of the elastic field
    assert np.all(np.abs(ratio_x - 1) < 0.15), ratio_x
    assert np.all(np.abs(ratio_y - 1) < 0.15), ratio_y
    assert np.all(s["centre_sy"][rows] < 0) and np.all(s["centre_sx"][rows] > 0), "compressed along the load, pulled across it"


def test_the_first_bonds_break_near_the_loaded_diameter(splitting):
    _, _, summary, r = splitting
    b = r.breaks
    assert len(b) >= 5
    first = np.argsort(b["step"], kind="stable")[:5]
    assert np.all(np.abs(b["x"][first] - D / 2) < 0.15 * D), b["x"][first]


def test_the_splitting_strength_is_the_peak_of_2F_over_pi_D_t(splitting):
    _, _, summary, r = splitting
    s, a = r.series, r.attrs
    force = 0.5 * (-s["force_top"] + s["force_bottom"])
    f_sp = 2 * np.abs(force).max() / (np.pi * D * a["depth_2d"])
    assert summary["splitting_strength"] == pytest.approx(f_sp, rel=1e-9)
    assert summary["force_max"] == pytest.approx(np.abs(force).max(), rel=1e-9)
    assert a["area"] == pytest.approx(np.pi * D * a["depth_2d"] / 2, rel=1e-12)
    assert summary["status"] == "stopped", "the stress falls below 0.3 x the peak: the disc splits"


def test_strips_are_the_grains_within_their_width_on_the_loaded_diameter(splitting):
    specimen = splitting[0]
    sc, o = specimen.scene, specimen.spec.outline
    for role in ("plate_bottom", "plate_top"):
        x = sc.positions[sc.indices(role), 0]
        assert len(x) >= 2
        assert np.all(np.abs(x - D / 2) <= o.strip / 2), "within the strip b = D/12"


def test_a_disc_outputs_as_densely_as_a_tension_run(splitting):
    """It fails by one brittle crack: at compression's 400 rows a 0.03 /s run of the 2D scene
    saw 53 % of its 49 breaks within one output interval (judged untrustworthy)."""
    from lmpdem.run.uniaxial import DEFAULT_ROWS

    specimen = splitting[0]
    test = UniaxialTest(specimen, UniaxialLoading("compression", 0.5, 4e-3, 0.3), Numerics(damping=0.08),
                        RunOutput(progress=False))
    planned = test.protocol.steps(test.timestep.dt)
    assert test.every <= planned // DEFAULT_ROWS["tension"] < planned // DEFAULT_ROWS["compression"]
