"""Confined compression (plates.model = "confined"): the servo-controlled lateral platens hold
sigma_3 through the run, the confined state's bulk modulus is the elastic closed form of the same
packing's uniaxial E and nu, the energy balance closes, the exported deck run by lmp is the API
run, and what cannot be done is refused naming the key."""
import re

import numpy as np
import pytest

from helpers import ROOT, interrupt, lmp_reproduces, small_spec
from lmpdem import (Numerics, ParameterError, Plates, RunOutput, UniaxialLoading, UniaxialTest,
                    build_specimen, read_results)
from lmpdem.io import compose, scenefile
from lmpdem.io.yade_script import write_yade
from lmpdem.specimen.geometry import Outline

SIGMA_3 = 1e6   # about a tenth of the small prism's unconfined strength (10-11 MPa)
LOADING = UniaxialLoading("compression", 1.0, 0.012, 0.5)


def confined_test(sigma_3, **kw):
    """The small 2D prism (about 200 grains, 30 mm) between the confined apparatus' platens."""
    sp = build_specimen(small_spec(plates=Plates("confined", 2e-3, 0.0, sigma_3), **kw))
    return UniaxialTest(sp, LOADING, Numerics(damping=0.08), RunOutput(progress=False))


def run(test, path):
    """(summary, series) of running ``test`` into ``path``."""
    return test.run(path), read_results(path).series


@pytest.fixture(scope="module")
def confined(tmp_path_factory):
    return run(confined_test(SIGMA_3), tmp_path_factory.mktemp("confined") / "c.h5")


@pytest.fixture(scope="module")
def unconfined(tmp_path_factory):
    """The same packing between the same frictionless axial platens, without lateral ones."""
    sp = build_specimen(small_spec(plates=Plates("wall", 2e-3)))
    test = UniaxialTest(sp, LOADING, Numerics(damping=0.08), RunOutput(progress=False))
    return run(test, tmp_path_factory.mktemp("unconfined") / "u.h5")


@pytest.fixture(scope="module")
def free(tmp_path_factory):
    return run(confined_test(0.0), tmp_path_factory.mktemp("free") / "f.h5")


def test_sigma_3_stays_within_2_percent_of_its_target(confined, unconfined):
    """From the end of the confining stage (hydrostatic: sigma_1 = sigma_3 too) through the
    peak and the softening to the stop rule; the balance of every platen's work closes."""
    summary, s = confined
    drive = s["drive"] > 0.5
    i0 = int(np.argmax(drive))
    assert 0 < i0 and drive[i0:].all() and summary["stop_reason"].startswith("stress below")
    err = np.abs(s["sigma_3"][drive] / SIGMA_3 - 1.0)
    assert err.max() < 0.02, err.max()
    assert summary["sigma_3_error_max"] == pytest.approx(err.max(), rel=1e-12)
    assert s["sigma_1"][i0 - 1] == pytest.approx(SIGMA_3, rel=0.02)   # the confined state
    assert s["n_broken_tension"][-1] + s["n_broken_shear"][-1] > 20
    assert np.nanmax(s["balance_error"]) < 1e-3, np.nanmax(s["balance_error"])
    # a confined specimen carries at least sigma_3 more axially (Mohr-Coulomb: k = (1 + sin phi) /
    # (1 - sin phi) >= 1)
    assert summary["sigma_1_at_peak"] > unconfined[0]["peak_stress"] + SIGMA_3
    # the strains come from the platens: compacted by the pressure, dilated once failing
    assert s["volumetric_strain_walls"][i0] < 0 < s["volumetric_strain_walls"][-1]
    assert summary["axial_strain_at_peak_deviator"] < 0


def test_without_confinement_the_lateral_platens_push_next_to_nothing(free, unconfined):
    """plates.confinement = 0: the lateral platens only follow the grains that push them (a
    dilating specimen's last fall outruns their correction's speed cap); the peak is the one
    between the axial platens alone within a tenth."""
    (summary, s), peak = free, unconfined[0]["peak_stress"]
    assert [k for k in s if k.startswith("sigma_")] and s["drive"].all()
    assert s["sigma_3"][: np.argmax(s["deviator"]) + 1].max() < 1e-3 * peak and s["sigma_3"].max() < 1e-2 * peak
    assert summary["sigma_1_at_peak"] == pytest.approx(peak, rel=0.1)


def test_the_confined_states_bulk_modulus_is_the_elastic_closed_form(confined, unconfined):
    """The bulk modulus of the hydrostatic confined state (the mean pressure (sigma_1 +
    sigma_3) / 2 over the area strain where the confining stage ends) against that of an
    isotropic plane medium with the same packing's E and nu, measured in a uniaxial run between
    the same frictionless axial platens (plates.model = "wall": E from 10-40 % of the peak, nu
    from the grains along the sides in the same window; the axial platens' contact compliance
    is in E and nu as it is in the confined state's strain).  A 2D specimen of discs is a plane medium: its in-plane strains under in-plane
    stresses are e_xx = (s_xx - nu s_yy) / E, e_yy = (s_yy - nu s_xx) / E (E and nu as the
    uniaxial run measures them, with the same depth), so a pressure p on every face gives the
    area strain -2 p (1 - nu) / E: K_2D = E / (2 (1 - nu)) (3D: E / (3 (1 - 2 nu))).  Within 15 %."""
    E, nu = unconfined[0]["young_modulus"], unconfined[0]["poisson_ratio"]
    assert 0.0 < nu < 0.5 and E > 1e9
    closed = E / (2.0 * (1.0 - nu))
    assert confined[0]["bulk_modulus_confined"] == pytest.approx(closed, rel=0.15)


@pytest.mark.parametrize("stop", [4500, 12000], ids=["in the confining stage", "in the drive"])
def test_an_interrupted_run_resumes_bit_for_bit(tmp_path, stop):
    """Checkpoints every 3 000 steps (the confining stage ends near step 6 000): a run resumed
    from one in either stage is the uninterrupted run (the platens' modes said again, their
    impulses and the observable's last ones restored)."""
    out = RunOutput(progress=False, every=300, checkpoint_every=3000)
    sp = build_specimen(small_spec(plates=Plates("confined", 2e-3, 0.0, SIGMA_3)))
    fast = UniaxialLoading("compression", 1.0, 0.004, 0.0)
    full = run(UniaxialTest(sp, fast, Numerics(damping=0.08), out), tmp_path / "full.h5")[1]
    part = UniaxialTest(sp, fast, Numerics(damping=0.08), out)
    part.add_reporter(interrupt(out.every, stop))
    with pytest.raises(KeyboardInterrupt):
        part.run(tmp_path / "part.h5")
    UniaxialTest(sp, fast, Numerics(damping=0.08), out).run(tmp_path / "part.h5", resume=True)
    resumed = read_results(tmp_path / "part.h5")
    assert resumed.attrs["resumed_from_step"] == 3000 * (stop // 3000)
    assert 0 < np.argmax(full["drive"] > 0.5) and full["step"][np.argmax(full["drive"] > 0.5)] > 4500
    for key in ("step", "stress", "strain", "sigma_1", "sigma_3", "volumetric_strain_walls", "drive", "W",
                "E_wall", "balance_error"):
        assert np.array_equal(full[key], resumed.series[key], equal_nan=True), key


def test_the_exported_deck_run_by_lmp_is_the_api_run(tmp_path):
    """The quick scene (inputs/confined_quick.toml) with its confining stage: lmp ends the stage
    at the step the API run does (fix halt on the same rule) and gives the API's stress and
    strain at every output."""
    scene = ROOT / "inputs" / "confined_quick.toml"
    test = compose.uniaxial_test(scenefile.load(scene, ["loading.final_strain=0.001", "loading.stop_fraction=0"]))
    assert test.apparatus.confinement == SIGMA_3
    assert [st.name for st in test.stages] == ["confinement", "compression"]
    api = run(test, tmp_path / "api.h5")[1]
    assert 0 < np.argmax(api["drive"] > 0.5)
    table = lmp_reproduces(test, scene, tmp_path / "lmp", api)
    # lmp's first run (the confining stage) ended where the API's did (its last row): at its
    # rule, before its bound
    first = int(re.search(r"Loop time of \S+ on \d+ procs for (\d+) steps", table["log"].read_text())[1])
    assert first == api["step"][api["drive"] < 0.5][-1] and first < test.stages[0].steps


def test_bad_keys_and_what_it_cannot_load_are_refused(tmp_path):
    with pytest.raises(ParameterError, match=r"plates.confinement = -1.0 Pa is outside the allowed range \[0, inf\) Pa"):
        Plates("confined", confinement=-1.0)
    with pytest.raises(ParameterError, match="plates.confinement = 1e\\+06 Pa needs plates.model = 'confined': "
                                             "'wall' has no lateral platens"):
        Plates("wall", confinement=1e6)
    with pytest.raises(ParameterError, match="plates.confinement"):
        scenefile.load(ROOT / "inputs" / "compression_2d.toml", ["plates.confinement=\"high\""])
    with pytest.raises(ParameterError, match="plates.model = 'confined' needs specimen.shape = 'prism'"):
        Plates("confined").apparatus.check_outline(Outline("dogbone", 0.03, 0.045, 0.02, 2))
    with pytest.raises(ParameterError, match="plates.model = 'confined' needs specimen.shape = 'prism'"):
        scenefile.load(ROOT / "inputs" / "compression_2d.toml", ["plates.model=\"confined\"",
                                                                 "specimen.preset=\"tension\""]).validate()
    with pytest.raises(ParameterError, match="plates.model = 'confined' only loads in compression"):
        scenefile.load(ROOT / "inputs" / "tension_2d.toml", ["plates.model=\"confined\""]).validate()
    with pytest.raises(ParameterError, match="loading.cycle_strains: cyclic loading turns the top plate"):
        scenefile.load(ROOT / "inputs" / "cyclic_compression_quick.toml", ["plates.model=\"confined\""]).validate()
    with pytest.raises(ParameterError, match="plates.model = 'confined' has no YADE counterpart in export-yade"):
        write_yade(confined_test(SIGMA_3), tmp_path / "c.py")
    assert not (tmp_path / "c.py").exists()
