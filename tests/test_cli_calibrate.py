"""``lmpdem calibrate`` on the command line: bad flags are one line naming the flag, before
anything runs."""
import pytest

from lmpdem import cli


@pytest.mark.parametrize("args, words", [
    (["--target", "E=30e9", "--target", "fc=43e6"], "unknown target 'fc'"),
    (["--target", "E=30e9", "--free", "E_c,T"], "2 free parameters for 1 targets"),
    (["--target", "E=30e9", "--tolerance", "1.5"], "--tolerance = 1.5 is outside the allowed range (0, 1)"),
    (["--target", "E=30e9", "--seeds", "0"], "--seeds = 0 is outside the allowed range [1, inf)"),
    (["--target", "E=30e9", "--budget", "1"], "--budget = 1 is outside the allowed range [2, inf)"),
    (["--target", "E=30e9", "--set", "material.E_c=-1"], "material.E_c = -1.0 Pa is outside the allowed range"),
    (["--target", "E=30e9", "--jobs", "0"], "--jobs must be at least 1, got 0"),
    (["--target", "E=30e9", "--executor", "dask"], "--executor dask needs --scheduler"),
    (["--target", "E=30e9", "--executor", "dask", "--scheduler", "tcp://127.0.0.1:1", "--jobs", "2"],
     "--jobs belongs to --executor local"),
])
def test_bad_flags_are_one_line(args, words, tmp_path, capsys):
    assert cli.main(["calibrate", "inputs/compression_2d.toml", *args, "-o", str(tmp_path / "c")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0], err
    assert not (tmp_path / "c" / "points").exists()   # nothing ran


def test_a_test_scene_is_refused(tmp_path, capsys):
    assert cli.main(["calibrate", "inputs/two_spheres_tension.toml", "--target", "E=30e9",
                     "-o", str(tmp_path)]) == 2
    assert "calibrate needs a concrete specimen" in capsys.readouterr().err
