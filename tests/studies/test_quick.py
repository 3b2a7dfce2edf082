"""Every study in its quick version (small specimens, 1 /s), through ``run_study`` into one
folder (shared points run once), with the paper's trend checked where the quick version shows
it: denser is stiffer and stronger, E grows in proportion to E_c, f_t falls with the height."""
import json
import os

import pytest

from lmpdem.studies import run_study, study, tasks

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("studies")


def quick(name, folder, **kw):
    """The report (JSON) of quick study ``name`` after running it."""
    states, files = run_study(name, folder, quick=True, jobs=os.cpu_count(), **kw)
    assert set(states.values()) == {"complete"}, states
    assert [f.suffix for f in files] == [".json", ".md", ".png"]
    return json.loads(files[0].read_text())


def by(report, mode, key):
    """{value: mean of key} of the points of ``mode``."""
    return {p["value"]: p["stats"][key]["mean"] for p in report["points"] if p["mode"] == mode}


def test_density(folder):
    r = quick("density", folder)
    for mode in ("compression", "tension"):
        for key in ("young_modulus", "peak_stress"):
            v = by(r, mode, key)
            assert v[125] > v[90], (mode, key, v)
    assert "rank correlation with V_I" in " ".join(r["findings"])


def test_contact_modulus(folder):
    from lmpdem.studies.metrics import loglog_slope

    r = quick("contact-modulus", folder)
    for mode in ("compression", "tension"):
        E = by(r, mode, "young_modulus")
        assert loglog_slope(list(E), list(E.values())) == pytest.approx(1.0, abs=0.15), E


def test_size_effect(folder):
    r = quick("size-effect", folder)
    f_t = by(r, "tension", "peak_stress")
    assert f_t[45] > f_t[90], f_t


def test_min_size(folder):
    r = quick("min-size", folder)
    n = by(r, "compression", "n_particles")
    assert n[0.5] > n[1.0]          # more fines; the f_t trend needs the paper's counts (full study)


@pytest.mark.parametrize("name", ["strain-rate", "damping", "dimension", "phases"])
def test_the_other_studies_run(name, folder):
    r = quick(name, folder)
    assert len(r["points"]) == len(study(name, True).points)
    assert all(p["stats"]["n"] == 1 for p in r["points"])


def test_energies_and_resume(folder):
    """The energies study reuses the points the other studies ran (nothing is run again), and
    its shares with the kinetic energy close the balance W."""
    def mtimes():
        return {t.path: t.path.stat().st_mtime_ns for t in tasks(study("energies", True), folder)}

    quick("energies", folder)
    before = mtimes()
    r = quick("energies", folder)
    assert mtimes() == before
    for p in r["points"]:
        shares = sum(p["stats"][f"{k}_at_peak"]["mean"] for k in ("elastic", "plastic", "damping", "broken", "kinetic"))
        assert shares == pytest.approx(1.0, abs=0.01)
    assert any(line.startswith("total energy W at the peak: compression / tension") for line in r["findings"])
