"""The command line: verify's table/JSON and exit code, export, errors naming the parameter."""
import json
import subprocess
import sys

import pytest


def lmpdem(*args, **kw):
    return subprocess.run([sys.executable, "-m", "lmpdem.cli", *args], capture_output=True, text=True, **kw)


def test_verify_json_and_exit_code():
    out = lmpdem("verify", "--case", "normal_stiffness_unbonded", "--json")
    assert out.returncode == 0, out.stderr
    (row,) = json.loads(out.stdout)
    assert set(row) >= {"name", "simulated", "analytic", "rel_error", "tolerance", "passed"}
    assert row["passed"] is True


def test_unknown_case_and_bad_override_are_errors(tmp_path):
    out = lmpdem("verify", "--case", "nope")
    assert out.returncode == 2 and "unknown verification case 'nope'" in out.stderr
    scene = tmp_path / "s.toml"
    scene.write_text('[pair]\nbonded = true\n')
    out = lmpdem("export", str(scene), "-o", str(tmp_path / "d"), "--set", "material.E_c=-1")
    assert out.returncode == 2 and "material.E_c" in out.stderr and "allowed range" in out.stderr


SCENE = __import__("helpers").ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml"


def test_nothing_is_overwritten_and_output_paths_are_checked_first(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text(SCENE.read_text())
    out = lmpdem("run", str(scene), "-o", str(scene))
    assert out.returncode == 2 and "input of this command" in out.stderr
    assert scene.read_text() == SCENE.read_text()
    (tmp_path / "old.h5").write_text("keep me")
    out = lmpdem("run", str(scene), "-o", str(tmp_path / "old.h5"))
    assert out.returncode == 2 and "--overwrite" in out.stderr
    assert (tmp_path / "old.h5").read_text() == "keep me"
    (tmp_path / "afile").write_text("")
    for bad, why in ((tmp_path / "afile" / "r.h5", "is a file, not a folder"), (tmp_path, "is a folder")):
        out = lmpdem("run", str(scene), "-o", str(bad))
        assert out.returncode == 2 and why in out.stderr and "Traceback" not in out.stderr
        assert "packing" not in out.stderr        # refused before anything was packed
    out = lmpdem("run", str(scene), "-o", str(tmp_path / "old.h5"), "--overwrite",
                 "--set", "output.progress=false", "--set", "loading.final_strain=0.0003")
    assert out.returncode == 0, out.stderr


def test_version_and_the_quiet_and_verbose_flags(tmp_path):
    import lmpdem as package

    out = lmpdem("--version")
    assert out.returncode == 0 and out.stdout.strip() == f"lmpdem {package.__version__}"
    run = ("run", str(SCENE), "--set", "output.progress=false", "--set", "loading.final_strain=0.0002")
    talk = lmpdem(*run, "-o", str(tmp_path / "a.h5"), "-v")     # -v after the command too
    assert talk.returncode == 0 and "lmpdem run: " in talk.stderr, talk.stderr
    quiet = lmpdem("-q", *run, "-o", str(tmp_path / "b.h5"))
    assert quiet.returncode == 0 and quiet.stderr.splitlines(), quiet.stderr   # the snapshots' warning
    assert all(ln.startswith("lmpdem: warning: ") for ln in quiet.stderr.splitlines()), quiet.stderr
    refused = lmpdem(*run, "-o", str(tmp_path / "b.h5"), "-q")   # errors are shown all the same
    assert refused.returncode == 2 and refused.stderr.startswith("lmpdem: error: "), refused.stderr


def test_one_error_style_for_bad_files_and_arguments(tmp_path):
    text = tmp_path / "notes.txt"
    text.write_text("not a results file")
    binary = tmp_path / "scene.toml"
    binary.write_bytes(bytes(range(256)))
    for args, what in ((["summary", str(text)], "not an HDF5 results file"),
                       (["summary", str(tmp_path / "missing.h5")], "does not exist"),
                       (["plot", str(text), "-o", str(tmp_path / "p")], "not an HDF5 results file"),
                       (["run", str(binary)], "not a valid TOML scene file")):
        out = lmpdem(*args)
        assert out.returncode == 2 and what in out.stderr, (args, out.stderr)
        assert out.stderr.count("\n") == 1 and "Traceback" not in out.stderr


def test_summary_of_a_header_only_file_and_json_without_nan(tmp_path):
    from lmpdem.run.results import ResultsFile

    empty = tmp_path / "empty.h5"
    ResultsFile(empty, {"lmpdem_version": "x"}).finish({})
    out = lmpdem("summary", str(empty))
    assert out.returncode == 3 and "no outputs recorded" in out.stdout
    r = tmp_path / "r.h5"
    assert lmpdem("run", str(SCENE), "-o", str(r), "--set", "output.progress=false",
                  "--set", "loading.final_strain=0.0003").returncode == 0
    out = lmpdem("summary", str(r), "--json")
    assert "NaN" not in out.stdout
    d = json.loads(out.stdout)
    assert d["post_peak"]["strain_softened"] is None     # never softened: null, not NaN
    out = lmpdem("plot", str(r), "-o", str(tmp_path / "p"), "--strains", "abc")
    assert out.returncode == 2 and "--strains" in out.stderr


def test_an_internal_fault_is_one_line_with_the_traceback_on_request(tmp_path, monkeypatch):
    from lmpdem import cli

    def broken(args):
        raise ZeroDivisionError("a fault of lmpdem")

    monkeypatch.setattr(cli, "_schema", broken)
    assert cli.main(["schema"]) == 1
    import pytest

    with pytest.raises(ZeroDivisionError):
        cli.main(["--debug", "schema"])


# -- nothing lost: --overwrite, exports, concurrent runs, planted files (issue 25) -------------

RUN = ("--set", "output.progress=false", "--set", "loading.final_strain=0.0003")


def test_overwrite_keeps_the_old_file_until_the_new_run_writes(tmp_path):
    import h5py

    keep = tmp_path / "keep.h5"
    assert lmpdem("run", str(SCENE), "-o", str(keep), *RUN).returncode == 0
    before = keep.read_bytes()
    for sets in (["--strict", "--set", "model.timestep_safety=0.9"],      # refused by a warning
                 ["--set", "model.timestep_safety=1.5"],                   # refused by the stability check
                 ["--set", "import.file=missing.txt"]):                    # an import that fails
        out = lmpdem("run", str(SCENE), "-o", str(keep), "--overwrite", *RUN, *sets)
        assert out.returncode == 2, out.stderr
        assert keep.read_bytes() == before and keep.with_suffix(".run").is_dir()
    out = lmpdem("run", str(SCENE), "-o", str(keep), "--overwrite", *RUN, "--set", "loading.final_strain=0.0002")
    assert out.returncode == 0, out.stderr
    with h5py.File(keep) as f:
        assert f.attrs["final_strain"] == 0.0002
    assert not list(tmp_path.glob(".keep.h5.*"))   # no temporary file left


def test_overwrite_never_deletes_a_folder_lmpdem_did_not_make(tmp_path):
    (tmp_path / "thesis.run").mkdir()
    (tmp_path / "thesis.run" / "chapter1.tex").write_text("ch. 1")
    out = lmpdem("run", str(SCENE), "-o", str(tmp_path / "thesis.h5"), "--overwrite", *RUN)
    assert out.returncode == 2 and "not made by lmpdem" in out.stderr
    assert (tmp_path / "thesis.run" / "chapter1.tex").read_text() == "ch. 1"
    assert not (tmp_path / "thesis.h5").exists()


def test_a_second_run_on_the_same_file_is_refused_in_one_line(tmp_path):
    import time

    out = tmp_path / "same.h5"
    first = subprocess.Popen([sys.executable, "-m", "lmpdem.cli", "run", str(SCENE), "-o", str(out),
                              "--set", "output.progress=false"], stderr=subprocess.PIPE, text=True)
    lock = tmp_path / "same.run" / ".lock"
    for _ in range(200):
        if lock.is_file() and lock.read_text().strip():
            break
        time.sleep(0.05)
    second = lmpdem("run", str(SCENE), "-o", str(out), "--overwrite", *RUN)
    assert first.wait(timeout=300) == 0, first.stderr.read()
    assert second.returncode == 2 and "another lmpdem run" in second.stderr
    assert second.stderr.count("\n") == 1
    assert lmpdem("summary", str(out)).returncode == 0    # the first run's file is whole


def test_commands_never_write_over_what_they_read(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text(SCENE.read_text())
    packing = tmp_path / "p.txt"
    assert lmpdem("export-packing", str(scene), "-o", str(packing)).returncode == 0
    imported = tmp_path / "imp.toml"
    imported.write_text(SCENE.read_text() + f'\n[import]\nfile = "{packing}"\n')
    results = tmp_path / "r.h5"
    assert lmpdem("run", str(scene), "-o", str(results), *RUN).returncode == 0
    (tmp_path / "afile").write_text("")
    texts = {p: p.read_bytes() for p in (scene, packing, imported, results)}
    for args in (["export-packing", scene, "-o", scene], ["export-yade", scene, "-o", scene],
                 ["export-yade", imported, "-o", packing], ["export-packing", imported, "-o", packing],
                 ["export-packing", scene, "-o", tmp_path], ["export", scene, "-o", results],
                 ["export-vtk", results, "-o", results], ["plot", results, "-o", results],
                 ["analyze", results, "-o", results], ["demo", "-o", tmp_path / "afile"],
                 ["run", scene, "-o", tmp_path / "x.run"], ["run", imported, "-o", packing]):
        out = lmpdem(*map(str, args))
        assert out.returncode == 2, (args, out.stderr)
        assert out.stderr.count("\n") == 1 and "internal error" not in out.stderr, (args, out.stderr)
    assert all(p.read_bytes() == t for p, t in texts.items())
    out = lmpdem("export-packing", str(scene), "-o", str(tmp_path / "new" / "dir" / "x.txt"))
    assert out.returncode == 0, out.stderr        # missing folders are made


def test_a_planted_plugin_in_the_run_folder_is_neither_loaded_nor_written_through(tmp_path):
    run = tmp_path / "r.run"
    run.mkdir()
    (run / ".lmpdem-run").write_text("{}")
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    (run / "lmpdemplugin.so").symlink_to(victim)
    (run / "scene.data").symlink_to(tmp_path / "victim2.txt")
    out = lmpdem("run", str(SCENE), "-o", str(tmp_path / "r.h5"), *RUN)
    assert out.returncode == 0, out.stderr
    assert victim.read_text() == "precious" and not (tmp_path / "victim2.txt").exists()
    (run / "lmpdemplugin.so").write_bytes(b"garbage")      # a file there is not loaded either
    out = lmpdem("run", str(SCENE), "-o", str(tmp_path / "r.h5"), "--overwrite", *RUN)
    assert out.returncode == 0, out.stderr


def test_usage_errors_are_one_line_and_none_unsets_a_key(tmp_path):
    out = lmpdem("run")
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and "lmpdem run --help" in out.stderr
    out = lmpdem("plan", str(SCENE), "--set", "model.timestep=1e-7", "--set", "model.timestep=none",
                 "--json")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["timestep_s"] != 1e-7


def test_resume_refuses_changes_before_packing(tmp_path):
    r = tmp_path / "r.h5"
    assert lmpdem("run", str(SCENE), "-o", str(r), *RUN).returncode == 0
    out = lmpdem("run", str(r), "--resume", "--set", "material.E_c=2e10")
    assert out.returncode == 2 and "material.E_c" in out.stderr and "placing" not in out.stderr
    out = lmpdem("run", str(SCENE), "-o", str(tmp_path / "k.h5"), "--set", "output.progress=false",
                 "--set", "output.checkpoint_every=2000", "--set", "loading.final_strain=0.0006")
    assert out.returncode == 0, out.stderr
    out = lmpdem("run", str(tmp_path / "k.h5"), "--resume")
    assert out.returncode == 2 and "complete" in out.stderr and "placing" not in out.stderr
    import h5py

    with h5py.File(tmp_path / "k.h5", "r+") as f:      # as if killed: no final record
        for key in ("status", "complete"):
            del f.attrs[key]
    for sets, what in ((["--set", "output.checkpoint_every=4000"], "output.checkpoint_every"),
                       (["--set", "material.E_c=2e10"], "material.E_c")):
        out = lmpdem("run", str(tmp_path / "k.h5"), "--resume", *sets)
        assert out.returncode == 2 and what in out.stderr and "placing" not in out.stderr, out.stderr
    out = lmpdem("run", str(tmp_path / "k.h5"), "--resume", "--set", "output.progress=true")
    assert out.returncode == 0, out.stderr


def test_an_edited_import_file_is_noticed_on_resume(tmp_path):
    import h5py

    packing = tmp_path / "p.txt"
    assert lmpdem("export-packing", str(SCENE), "-o", str(packing)).returncode == 0
    scene = tmp_path / "imp.toml"
    scene.write_text(SCENE.read_text() + f'\n[import]\nfile = "{packing}"\n')
    r = tmp_path / "r.h5"
    out = lmpdem("run", str(scene), "-o", str(r), "--set", "output.progress=false",
                 "--set", "output.checkpoint_every=2000", "--set", "loading.final_strain=0.0006")
    assert out.returncode == 0, out.stderr
    with h5py.File(r, "r+") as f:
        for key in ("status", "complete"):
            del f.attrs[key]
    lines = packing.read_text().splitlines()
    lines[-1] = lines[-1][:-3] + "9" + lines[-1][-2:]     # one radius, a digit off
    packing.write_text("\n".join(lines) + "\n")
    out = lmpdem("run", str(r), "--resume")
    assert out.returncode == 2 and "changed since the run started" in out.stderr, out.stderr


def test_sigterm_during_packing_exits_130_and_leaves_no_temporary_folder(tmp_path):
    import os
    import signal
    import time

    env = {**os.environ, "LMPDEM_CACHE": str(tmp_path / "cache"), "TMPDIR": str(tmp_path / "tmp")}
    (tmp_path / "tmp").mkdir()
    # four times the demo's area: a packing of several seconds
    p = subprocess.Popen([sys.executable, "-m", "lmpdem.cli", "run", str(SCENE), "-o",
                          str(tmp_path / "r.h5"), "--set", "specimen.width=0.06", "--set",
                          "specimen.height=0.06"], stderr=subprocess.PIPE, text=True, env=env)
    said = [p.stderr.readline()]
    while said[-1] and "placing" not in said[-1]:
        said.append(p.stderr.readline())
    assert "placing" in said[-1], said
    for _ in range(400):                          # until the settling run has its folder
        if any((tmp_path / "tmp").iterdir()):
            break
        time.sleep(0.025)
    assert any((tmp_path / "tmp").iterdir()), said
    time.sleep(0.2)
    p.send_signal(signal.SIGTERM)
    code = p.wait(timeout=60)
    err = "".join(said) + p.stderr.read()
    assert code == 130, err
    assert "lmpdem run:" not in err, err          # it was still packing
    assert "interrupted (SIGTERM); no results file was written" in err, err
    assert not (tmp_path / "r.h5").exists() and list((tmp_path / "tmp").iterdir()) == []


def test_a_scene_beyond_the_limits_is_refused_before_packing_unless_forced(tmp_path):
    out = lmpdem("run", str(SCENE), "-o", str(tmp_path / "r.h5"), "--set", "loading.strain_rate=1e-6")
    assert out.returncode == 2 and "loading.strain_rate" in out.stderr and "--force" in out.stderr
    assert out.stderr.count("\n") == 1 and not (tmp_path / "r.h5").exists()
    out = lmpdem("plan", str(SCENE), "--set", "material.E_c=1e30", "--json")
    assert out.returncode == 0 and any("material.E_c" in w for w in json.loads(out.stdout)["warnings"])


def _damaged_files(tmp_path):
    """Results files a user may hand to the commands: without series, flipped bytes, a
    checkpoint record that is not JSON, a run that failed at step 0."""
    import h5py

    good = tmp_path / "good.h5"
    assert lmpdem("run", str(SCENE), "-o", str(good), *RUN).returncode == 0
    files = {}
    files["no_series"] = tmp_path / "no_series.h5"
    files["no_series"].write_bytes(good.read_bytes())
    with h5py.File(files["no_series"], "r+") as f:
        del f["series"]
    flipped = bytearray(good.read_bytes())
    for k in range(200):
        flipped[len(flipped) // 3 + 7 * k] ^= 0xFF
    files["flipped"] = tmp_path / "flipped.h5"
    files["flipped"].write_bytes(bytes(flipped))
    files["bad_checkpoint"] = tmp_path / "bad_checkpoint.h5"
    files["bad_checkpoint"].write_bytes(good.read_bytes())
    with h5py.File(files["bad_checkpoint"], "r+") as f:
        f.attrs["checkpoint"] = "{not json"
        f.attrs["scene_values"] = "[oops"
        del f.attrs["complete"]
    files["failed_at_0"] = tmp_path / "failed_at_0.h5"
    out = lmpdem("run", str(SCENE), "-o", str(files["failed_at_0"]), *RUN, "--set", "model.contact_slots=1",
                 "--set", "loading.strain_rate=100")
    files["failed_at_0"].exists() or files.pop("failed_at_0")
    return files


def test_damaged_results_files_give_one_line_errors(tmp_path):
    for name, path in _damaged_files(tmp_path).items():
        for args in (["summary", path], ["plot", path, "-o", tmp_path / f"p_{name}"],
                     ["analyze", path, "-o", tmp_path / f"a_{name}"], ["export-vtk", path, "-o", tmp_path / f"v_{name}"],
                     ["run", path, "--resume"]):
            out = lmpdem(*map(str, args))
            assert out.returncode in (0, 2, 3), (name, args, out.stderr)   # never 1: internal
            assert "internal error" not in out.stderr and "Traceback" not in out.stderr, (name, args, out.stderr)


def test_out_of_memory_is_one_line_naming_what_to_change(monkeypatch, capsys):
    from lmpdem import cli

    def greedy(args):
        raise MemoryError()

    monkeypatch.setattr(cli, "_schema", greedy)
    assert cli.main(["schema"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "out of memory" in err and "grading.d_min" in err


def test_a_full_disk_anywhere_is_one_line(monkeypatch, capsys):
    import errno

    from lmpdem import cli

    def full(args):
        raise OSError(errno.ENOSPC, "No space left on device", "out/x.npz")

    monkeypatch.setattr(cli, "_schema", full)
    assert cli.main(["schema"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no space left on the disk for out/x.npz" in err


def test_a_specimen_without_plate_grains_is_refused_before_the_run(tmp_path):
    out = lmpdem("run", str(SCENE), "-o", str(tmp_path / "r.h5"), "--set", "plates.thickness=1e-9")
    assert out.returncode == 2 and "plates.thickness" in out.stderr and "plate_bottom" in out.stderr
    assert not (tmp_path / "r.h5").exists()


def test_an_interrupted_demo_or_study_names_what_it_left(tmp_path, monkeypatch):
    from lmpdem import UniaxialTest, cli
    from lmpdem.demo import run_demo
    from lmpdem.errors import Interrupted

    def ctrl_c(self, path, **kw):
        raise KeyboardInterrupt

    monkeypatch.setattr(UniaxialTest, "run", ctrl_c)
    with pytest.raises(Interrupted) as caught:
        run_demo(tmp_path)
    assert caught.value.args == ("SIGINT", tmp_path / "demo.h5")
    (tmp_path / "points").mkdir()
    line = cli._interrupted_line(Interrupted("SIGINT", tmp_path / "points"))
    assert line == f"lmpdem: interrupted (SIGINT); the runs under {tmp_path / 'points'} say so: run the same command again to resume"


def test_verify_prints_each_row_as_its_case_finishes():
    import time

    p = subprocess.Popen([sys.executable, "-m", "lmpdem.cli", "verify", "--case", "normal_stiffness_unbonded",
                          "--case", "bond_tension_break"], stdout=subprocess.PIPE, text=True)
    header, first = p.stdout.readline(), p.stdout.readline()
    t_first = time.perf_counter()
    rest = p.stdout.read()
    p.wait(timeout=120)
    # the second case runs in its own process (seconds) after the first row was printed
    assert time.perf_counter() - t_first > 0.3 and p.returncode == 0
    assert header.startswith("case") and first.startswith("normal_stiffness_unbonded") and "PASS" in first
    assert rest.splitlines()[-1] == "2/2 cases passed"


def test_demo_refuses_to_replace_an_earlier_demo_unless_told(tmp_path):
    (tmp_path / "demo.h5").write_text("last week's demo")
    out = lmpdem("demo", "-o", str(tmp_path))
    assert out.returncode == 2 and "--overwrite" in out.stderr and out.stderr.count("\n") == 1, out.stderr
    assert (tmp_path / "demo.h5").read_text() == "last week's demo"
