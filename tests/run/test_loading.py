"""Plate models (lmpdem.plates): the paper's free plate grains, rigid plates, frictionless
platens: the energy balance through failure, what each does to the specimen's ends, refusals."""
import numpy as np
import pytest

from helpers import ROOT, compression_sampling, small_spec
from lmpdem import ParameterError
from lmpdem.run import reader
from lmpdem.io import compose, scenefile
from lmpdem import Numerics
from lmpdem import Plates, UniaxialLoading
from lmpdem import build_specimen
from lmpdem import RunOutput, UniaxialTest


def run(tmp_path, mode, plate_model, **out):
    sp = build_specimen(small_spec(mode, plate_model=plate_model))
    strain, stop, damping = (0.012, 0.5, 0.08) if mode == "compression" else (3e-3, 0.2, 0.1)
    loading, model = UniaxialLoading(mode, 1.0, strain, stop), Numerics(damping=damping)
    test = UniaxialTest(sp, loading, model, compression_sampling(sp, loading, model, RunOutput(progress=False, **out)))
    path = tmp_path / f"{mode}_{plate_model}.h5"
    return test.run(path), reader.read(path)


@pytest.mark.parametrize("mode, plate_model", [("compression", "grains"), ("compression", "rigid"),
                                               ("compression", "wall"), ("tension", "grains"),
                                               ("tension", "rigid")])
def test_energy_balance_through_failure(tmp_path, mode, plate_model):
    summary, r = run(tmp_path, mode, plate_model)
    s = r.series
    assert summary["stop_reason"].startswith("stress below"), "the run went through failure"
    assert summary["n_bonds_broken"] > 20
    # every output, from the first step to the last: W = E_e + dE_k + D
    assert np.nanmax(s["balance_error"]) < 1e-3, np.nanmax(s["balance_error"])
    if plate_model == "wall":
        assert np.max(s["E_wall"]) > 0 and r.attrs["n_particles"] == summary["n_particles"]
    else:
        assert np.all(s["E_wall"] == 0)


def anchored(snap, role):
    """Ids of the grains of plate ``role`` glued to the specimen by two bonds or more (a grain
    held by one normal-only bond has no lateral stiffness and slides off sideways)."""
    roles = dict(zip(snap["id"], snap["role"]))
    count = {}
    for a, b in snap["bonds"]:
        if roles[a] != roles[b]:
            for p in (a, b):
                count[p] = count.get(p, 0) + (roles[p] == role)
    return np.array(sorted(i for i, c in count.items() if c >= 2))


def lateral_slope(first, last, ids):
    """Least-squares slope of the lateral displacement over x: the lateral strain of the grains."""
    x0 = first["x"][np.isin(first["id"], ids), 0]
    x1 = last["x"][np.isin(last["id"], ids), 0]
    return np.polyfit(x0, x1 - x0, 1)[0]


def test_plate_grains_spread_with_the_specimen_rigid_plates_do_not(tmp_path):
    """At 0.15 % compression (before the peak) the anchored grains of each free plate spread
    laterally, on average by more than half the specimen's lateral strain at mid-height; the
    grains of a rigid plate keep their offsets to round-off."""
    for model in ("grains", "rigid"):
        summary, r = run(tmp_path, "compression", model, snapshots=(0.0, 1.5e-3))
        first, last = r.snapshots[0], r.snapshots[-1]
        lateral = r.series["lateral_strain"][r.series["step"] == last["attrs"]["step"]][0]
        assert lateral > 1e-4, "the specimen bulges"
        slopes = []
        for role in (1, 2):
            ids = anchored(first, role)
            assert len(ids) >= 4
            slopes.append(lateral_slope(first, last, ids))
            if model == "rigid":
                x0 = first["x"][first["role"] == role, 0]
                x1 = last["x"][last["role"] == role, 0]
                assert np.max(np.abs((x1 - x1.mean()) - (x0 - x0.mean()))) < 1e-12
        if model == "grains":
            assert min(slopes) > 0.1 * lateral and np.mean(slopes) > 0.5 * lateral, (slopes, lateral)
        else:
            assert max(abs(v) for v in slopes) < 1e-9


def test_walls_make_no_plate_grains_and_measure_over_the_height():
    sp = build_specimen(small_spec(plate_model="wall"))
    assert np.all(sp.scene.role == 0) and sp.spec.plate_t == 0.0
    test = UniaxialTest(sp, UniaxialLoading("compression", 1.0, 1e-3), Numerics(damping=0.08),
                        RunOutput(progress=False))
    assert test.gauge.length == sp.spec.outline.height
    cmds = test.commands()
    assert sum("lmpdem/platen" in c for c in cmds) == 2


def test_wall_plates_refuse_tension_before_packing(tmp_path):
    with pytest.raises(ParameterError, match="plates.model = 'wall'.*tension"):
        Plates("wall").apparatus.check("tension")
    scene = tmp_path / "s.toml"
    scene.write_text('[specimen]\npreset = "tension"\ndimension = 2\n[plates]\nmodel = "wall"\n'
                     '[loading]\nmode = "tension"\n[packing]\nmax_relax_steps = 1\n')
    with pytest.raises(ParameterError, match="plates.model = 'wall'"):
        compose.uniaxial_test(scenefile.load(scene))
    with pytest.raises(ParameterError, match="plates.model"):
        Plates("glued")


def test_demo_softens_after_its_peak_like_the_paper(tmp_path):
    """The paper's Fig. 3A shape: the largest stress by 0.3 % strain, no re-hardening (peak at
    most 1.15 x the stress before the first 10 % drop), below 0.8 x peak before 1.5 x the peak
    strain."""
    spec = scenefile.load(ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml",
                          ["output.progress=false", "output.snapshots=[]"])
    summary = compose.uniaxial_test(spec).run(tmp_path / "demo.h5")
    shape = summary["post_peak"]
    assert abs(summary["strain_at_peak"]) <= 3e-3
    assert shape["rehardening"] <= 1.15
    assert shape["softened_over_peak_strain"] < 1.5


def test_the_strain_over_the_whole_height_or_between_the_plates(tmp_path):
    """output.strain_length: the gauge length L0 is H - 2 t_p (default) or H; the strain is the
    plates' relative displacement over it and the top plate moves at strain_rate x L0."""
    from lmpdem.run.reader import read

    sp = build_specimen(small_spec())
    H, t = sp.spec.outline.height, sp.spec.plate_t
    for choice, length in (("between_plates", H - 2 * t), ("height", H)):
        path = tmp_path / f"{choice}.h5"
        UniaxialTest(sp, UniaxialLoading(strain_rate=1.0, final_strain=1e-4), Numerics(),
                     RunOutput(progress=False, every=100, strain_length=choice)).run(path)
        r = read(path)
        assert r.attrs["gauge_length"] == length and r.attrs["strain_length"] == choice
        assert np.allclose(r.series["strain"], r.series["displacement"] / length, rtol=1e-12, atol=0)
        assert abs(r.series["velocity_top"][-1] + 1.0 * length) < 1e-12 * length
