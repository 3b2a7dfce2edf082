"""The calibration's search on a small specimen: targets made by running a known parameter set
are recovered from a start 2x off in every free parameter, and a target set outside the model's
reach is refused with the reason, after the runs that show it."""
import math

import pytest

from lmpdem.calibration import calibrate
from lmpdem.calibration.trials import Trials
from lmpdem.studies.definitions import INPUTS, QUICK

pytestmark = pytest.mark.slow

SCENE = INPUTS / "compression_2d.toml"
#: the quick study's specimen (a couple of hundred grains) at 1 /s
SETS = (*QUICK, "loading.strain_rate=1")
#: the parameters the targets are made with: the paper's (C/T = 5.6: no bond breaks in shear)
TRUE = {"E_c": 15e9, "T": 25e6, "C": 140e6}
#: 2x off in each: E_c and C up, T down
START = {"E_c": 30e9, "T": 12.5e6, "C": 280e6}
KEYS = {"E_c": "material.E_c", "T": "material.tensile", "C": "material.cohesion"}
GUESS = {"E": 6e9, "f_c": 1e7, "f_t": 2.7e6}   # what the loading's reach is sized by
#: this specimen's strengths move by up to 20 % for a 1 % change of T (a couple of hundred
#: grains: a few bonds decide the peak; measured on this search's path: f_c 11.6 / 9.70 MPa at
#: T = 25.3 / 25.0 MPa, f_t 2.06 / 2.88 MPa at T = 23.0 / 24.7 MPa), so it is asked within 10 %
TOLERANCE = 0.1
#: evaluations the recovery may take (start, structure step, the search's steps)
BUDGET = 8


def _start_sets(params):
    return (*SETS, *(f"{KEYS[n]}={v:g}" for n, v in params.items()))


@pytest.fixture(scope="module")
def targets(tmp_path_factory):
    out = tmp_path_factory.mktemp("targets")
    e, = Trials(SCENE, GUESS, 1, out, SETS).evaluate([TRUE])
    return {k: e.mean[k] for k in GUESS}


def test_recovers_known_parameters(targets, tmp_path):
    # the targets' own reach, so that the runs at TRUE are the runs the targets came from
    out, files = calibrate(SCENE, targets, tmp_path, seeds=1, tolerance=TOLERANCE, budget=BUDGET,
                           sets=_start_sets(START))
    assert out.met, out.reason
    assert len(out.history) <= BUDGET
    for k, v in targets.items():
        assert abs(out.best.mean[k] / v - 1) <= TOLERANCE
    # E_c and T within twice the tolerance over their largest sensitivity (about 1: both
    # measured from the runs); C hardly moves a target while no bond breaks in shear (above
    # C/T = 2 on this specimen, the cohesion sweep of docs/calibration.md): any C from about
    # TRUE's up is as good, none far below it
    J = out.jacobian
    assert J is not None and J.shape == (3, 3)
    for j, name in enumerate(out.free[:2]):
        s = max(abs(J[:, j]))
        assert s > 0.5 and abs(math.log(out.best.params[name] / TRUE[name])) <= 2 * TOLERANCE / s, (name, s)
    assert out.best.params["C"] >= 0.5 * TRUE["C"]
    assert all(f.is_file() for f in files)
    assert "[material]" in files[0].read_text()


def test_out_of_reach_is_refused(targets, tmp_path):
    wanted = dict(targets, f_c=3 * targets["f_c"])   # f_c/f_t three times the model's
    out, _ = calibrate(SCENE, wanted, tmp_path, seeds=1, tolerance=TOLERANCE, budget=12,
                       sets=_start_sets(TRUE))
    assert not out.met
    assert out.unreachable.startswith("f_c/f_t = "), out.unreachable
    assert "out of reach with free E_c, T, C" in out.unreachable
    # the runs that show it: more C (at the same T) changed nothing, f_c/f_t never came near
    ratio = wanted["f_c"] / wanted["f_t"]
    assert any(e.params["C"] / e.params["T"] > 1.2 * TRUE["C"] / TRUE["T"] for e in out.history)
    assert all(e.mean["f_c"] / e.mean["f_t"] < 0.6 * ratio for e in out.history)


def test_a_rerun_reuses_every_run_and_goes_on(targets, tmp_path):
    """An interrupted (here: out of budget) calibration run again with a larger budget takes the
    same path: every results file of the first is read back, none run again."""
    first, _ = calibrate(SCENE, targets, tmp_path, seeds=1, tolerance=0.01, budget=2,
                         sets=_start_sets(START))
    assert first.reason == "budget spent (2 evaluations)"
    files = {p: p.stat().st_mtime_ns for p in (tmp_path / "points").glob("*.h5")}
    assert len(files) == 4   # two evaluations, a compression and a tension run each
    again, _ = calibrate(SCENE, targets, tmp_path, seeds=1, tolerance=0.01, budget=3,
                         sets=_start_sets(START))
    assert [e.params for e in again.history[:2]] == [e.params for e in first.history]
    assert all(p.stat().st_mtime_ns == t for p, t in files.items())
    assert len(again.history) == 3 and len(list((tmp_path / "points").glob("*.h5"))) > 4
