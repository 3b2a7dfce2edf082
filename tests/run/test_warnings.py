"""Warnings before a run that cannot be trusted or will not finish, each naming the setting to
change; `lmpdem run --strict` refuses to run instead."""
import dataclasses
import logging
import subprocess
import sys

import pytest

from helpers import ROOT, small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen

SCENE = ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml"


def lmpdem(*args):
    return subprocess.run([sys.executable, "-m", "lmpdem.cli", *map(str, args)], capture_output=True,
                          text=True, timeout=600)


@pytest.mark.parametrize("sets, key", [
    (["model.timestep_safety=0.9"], "model.timestep_safety"),
    (["material.E_c=1e18"], "loading.strain_rate"),
    (["packing.max_relax_steps=1", "packing.cache=false"], "packing.max_relax_steps"),
    (["output.snapshots=[0.5e-3, 0.02]"], "output.snapshots"),
])
def test_strict_refuses_what_a_warning_names(tmp_path, sets, key):
    # --force: past plan's limits (E_c = 1e18 is beyond them), to the run's own warnings
    args = ["run", SCENE, "-o", tmp_path / "r.h5", "--strict", "--force", "--set", "output.progress=false"]
    for s in sets:
        args += ["--set", s]
    out = lmpdem(*args)
    assert out.returncode == 2 and key in out.stderr and "(--strict)" in out.stderr
    assert not (tmp_path / "r.h5").exists()


def test_without_strict_the_warning_is_printed_and_the_run_goes_on(tmp_path):
    out = lmpdem("run", SCENE, "-o", tmp_path / "r.h5", "--set", "output.progress=false",
                 "--set", "output.snapshots=[0.02]", "--set", "loading.final_strain=0.0003")
    assert out.returncode == 0 and "lmpdem: warning: output.snapshots [0.02]" in out.stderr


def test_too_few_bonds_to_carry_load_is_named():
    sp = build_specimen(small_spec())
    sparse = dataclasses.replace(sp.scene, bonds=sp.scene.bonds[::3], interactions=sp.scene.interactions)
    stats = {**sp.stats, "coordination_bonds_specimen": 4.0 / 3}
    test = UniaxialTest(dataclasses.replace(sp, scene=sparse, stats=stats), UniaxialLoading(), Numerics(),
                        RunOutput(progress=False))
    assert any("bonds per grain" in w and "grading.volume_ratio" in w for w in test.warnings())
    assert not UniaxialTest(sp, UniaxialLoading(), Numerics(), RunOutput(progress=False)).warnings()


def test_a_long_packing_says_how_it_is_going_through_the_lmpdem_logger(monkeypatch, caplog):
    from lmpdem.specimen import packing

    monkeypatch.setattr(packing, "PROGRESS_EVERY_S", 0.0)
    caplog.set_level(logging.INFO, logger="lmpdem")
    spec = small_spec(packing=packing.PackingSettings(seed=11, cache=False))
    build_specimen(spec)
    said = [r.getMessage() for r in caplog.records if r.name.startswith("lmpdem")]
    assert said and all("settling the packing" in m or "placing" in m for m in said)
    assert any("unbalanced force ratio" in m for m in said)
