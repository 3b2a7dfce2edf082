"""The command line: verify's table/JSON and exit code, export, errors naming the parameter."""
import json
import subprocess
import sys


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
    assert out.returncode == 2 and "input of this run" in out.stderr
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
