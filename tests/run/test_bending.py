"""Three-point bending on small beams: the initial stiffness of an unnotched beam against
Timoshenko's beam theory with the E and nu of a uniaxial compression of the same packing (a prism
of the beam's outline packs to the same grains), and a notched beam's fracture energy, load
returning to near zero and crack-mouth opening."""
import numpy as np
import pytest

from lmpdem import (GradingCurve, Numerics, Outline, Plates, RunOutput, SpecimenSpec, UniaxialLoading,
                    UniaxialTest, build_specimen, read_results)

L, H, S = 0.15, 0.03, 0.12
GRADING = GradingCurve(1e-3, 1.5e-3, 3e-3)


def run(tmp, outline, final_strain=4e-3, stop=0.3, rate=1.0, snapshots=()):
    specimen = build_specimen(SpecimenSpec(outline, GRADING, plates=Plates("grains", 1.5e-3)))
    test = UniaxialTest(specimen, UniaxialLoading("compression", rate, final_strain, stop), Numerics(damping=0.08),
                        RunOutput(progress=False, snapshots=snapshots))
    path = tmp / f"{outline.shape}.h5"
    return specimen, test.run(path), read_results(path)


def timoshenko_stiffness(E, nu, t):
    """F / deflection at mid-span of a simply supported beam under a central load: bending
    S^3 / (48 E I) and shear S / (4 kappa G A), kappa = 5/6 for a rectangle."""
    I, A, G = t * H**3 / 12, t * H, E / (2 * (1 + nu))
    return 1 / (S**3 / (48 * E * I) + S / (4 * 5 / 6 * G * A))


def test_an_unnotched_beam_is_as_stiff_as_timoshenko_says(tmp_path):
    prism, uniaxial, _ = run(tmp_path, Outline("prism", L, H), rate=0.5)
    beam, _, r = run(tmp_path, Outline("beam", L, H, span=S), rate=0.5)
    assert np.array_equal(prism.scene.positions, beam.scene.positions), "the same packing"
    s, a = r.series, r.attrs
    force, deflection = np.abs(s["stress"]) * a["area"], np.abs(s["displacement"])
    rising = np.arange(len(force)) < np.argmax(force)
    window = rising & (force >= 0.1 * force.max()) & (force <= 0.4 * force.max())
    assert window.sum() >= 5
    k = np.polyfit(deflection[window], force[window], 1)[0]
    expected = timoshenko_stiffness(uniaxial["young_modulus"], uniaxial["poisson_ratio"], a["depth_2d"])
    # measured 0.96 (E 6.53 GPa, nu 0.29); at a compression run's output interval a 20 mm high beam
    # gave 1.25 against the E of its squat 120 x 20 mm prism (5.47 GPa; taller prisms of the
    # grading 6.4-7.2 GPa), and this one 0.91 at 1 /s
    assert k / expected == pytest.approx(1.0, abs=0.15)


@pytest.fixture(scope="module")
def notched(tmp_path_factory):
    outline = Outline("beam", L, H, span=S, notch_depth=0.2 * H, notch_width=2e-3)
    return run(tmp_path_factory.mktemp("notched"), outline, final_strain=0.05, stop=0.05, snapshots=(0.0, 0.003))


def test_a_notched_beam_separates_and_its_fracture_energy_is_the_work_over_the_ligament(notched):
    _, summary, r = notched
    s, a = r.series, r.attrs
    assert summary["status"] == "stopped", "the load fell below 5 % of its peak"
    force = np.abs(0.5 * (-s["force_top"] + s["force_bottom"]))
    assert force[-1] < 0.06 * force.max()
    assert a["ligament_area"] == pytest.approx((H - 0.2 * H) * a["depth_2d"], rel=1e-12)
    d = np.abs(s["displacement"] - s["displacement"][0])
    work = np.sum(0.5 * (force[1:] + force[:-1]) * np.diff(d))
    assert summary["fracture_energy"] > 0
    assert summary["fracture_energy"] == pytest.approx(work / a["ligament_area"], rel=1e-9)
    assert summary["flexural_strength"] == pytest.approx(
        3 * force.max() * S / (2 * a["depth_2d"] * (H - 0.2 * H) ** 2), rel=1e-9)


def test_the_crack_mouth_opens_as_the_beam_softens(notched):
    _, summary, r = notched
    cmod, force = r.series["cmod"], np.abs(r.series["stress"])
    ip = int(np.argmax(force))
    assert summary["cmod_at_peak"] == cmod[ip] and cmod[ip] > 0
    assert cmod[-1] > 3 * cmod[ip], "the crack opens after the peak"
    b = r.breaks
    assert len(b) and np.median(np.abs(b["x"] - L / 2)) < 0.1 * L, "the crack runs up from the notch"


def test_the_localized_zone_crosses_the_ligament_above_the_notch(notched):
    from lmpdem.analysis.fracture_plots import ligament_zones
    from lmpdem.analysis.readers import load

    zones = ligament_zones(load(notched[1]["file"]))
    assert len(zones) == 1 and zones[0]["localized"], zones
    assert abs(zones[0]["x"] - L / 2) < 0.1 * L and 0 < zones[0]["width"] < H
