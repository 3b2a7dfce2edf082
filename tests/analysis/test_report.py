"""``lmpdem analyze``: every figure and the numbers of a small run, the results file left as it
was; what a file lacks is skipped with a note naming the option that produces it."""
import hashlib
import json
import shutil

import h5py
import numpy as np
import pytest

from lmpdem import read_results
from lmpdem.analysis import analyze
from lmpdem.cli import main

FIGURES = {"micro_cracks.png", "micro_contacts.png", "micro_void_ratio.png", "micro_void_maps.png",
           "micro_rotation_maps.png", "micro_rotation_series.png", "micro_fluctuations.png",
           "micro_vortex_rotation.png", "micro_forces.png", "micro_chain_forces.png",
           "micro_displacements.png", "micro_profiles.png", "micro_damage.png"}


def digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_analyze_writes_every_figure_and_leaves_the_file_unchanged(tension_run, tmp_path):
    before, stamp = digest(tension_run), tension_run.stat().st_mtime_ns
    numbers, files = analyze(tension_run, tmp_path)
    assert digest(tension_run) == before and tension_run.stat().st_mtime_ns == stamp
    assert {f.name for f in files} == FIGURES | {"analysis.json"}
    assert all(f.stat().st_size > 1000 for f in files)
    saved = json.loads((tmp_path / "analysis.json").read_text())
    assert saved["map_strains"] == pytest.approx(numbers["map_strains"]) and saved["notes"] == []
    raw = read_results(tension_run)
    # the crack counts are the breaks logged up to each map's snapshot
    for row in numbers["cracks"]["at_strains"]:
        step = next(s["attrs"]["step"] for s in raw.snapshots if abs(s["attrs"]["strain"]) == row["strain"])
        done = raw.breaks[raw.breaks["step"] <= step]
        assert (row["tension"], row["shear"]) == (np.sum(done["mode"] == 1), np.sum(done["mode"] == 2))
    e = numbers["voids"]["e"]
    assert len(e) == 4 and all(0.02 < v < 0.5 for v in e)
    assert numbers["forces"]["extremes"][0]["max_tension_N"] > 0
    assert numbers["fluctuations"]["window_steps"] == 500
    loc = numbers["localization"]
    assert len(loc["sections"]) == 3 and all(r["damage_zone"]["pairs"] > 0 for r in loc["sections"])


def test_a_file_without_windows_says_which_option_gives_them(tension_run, tmp_path):
    bare = tmp_path / "bare.h5"
    shutil.copy(tension_run, bare)
    with h5py.File(bare, "a") as f:
        for g in f["snapshots"].values():
            if "x_window" in g:          # the last snapshot lies within 500 steps of the end
                del g["x_window"]
    numbers, files = analyze(bare, tmp_path / "out")
    assert "micro_fluctuations.png" not in {f.name for f in files} and numbers["fluctuations"] == {}
    assert any("output.fluctuation_window" in n for n in numbers["notes"])


def test_cli(tension_run, tmp_path, capsys):
    assert main(["analyze", str(tension_run), "-o", str(tmp_path / "a"), "--strain", "4.5e-4",
                 "--section", "0.0225,0.005,0.0225,0.04"]) == 0
    saved = json.loads((tmp_path / "a" / "analysis.json").read_text())
    assert len(saved["map_strains"]) == 1 and len(saved["localization"]["sections"]) == 1
    assert main(["analyze", str(tension_run), "-o", str(tmp_path / "b"), "--strain", "0.01"]) == 2
    assert "output.snapshots" in capsys.readouterr().err
    assert main(["analyze", str(tension_run), "-o", str(tmp_path / "c"), "--section", "1,2"]) == 2
    assert "X0,Y0,X1,Y1" in capsys.readouterr().err
