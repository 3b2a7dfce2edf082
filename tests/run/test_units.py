"""Every number of a results file carries its unit, from the one table (lmpdem.run.units) that
docs/results.md's unit columns agree with; the printed summary shows units; the file says where
it came from; the reader gives snapshots on demand and the series as a table."""
import json
import re

import h5py
import pytest

from helpers import ROOT, small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen, read_results
from lmpdem.run import units
from lmpdem.run.provenance import packing_sha256
from lmpdem.run.reader import Snapshots
from lmpdem.run.summary import format_summary


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    sp = build_specimen(small_spec("compression"))
    loading = UniaxialLoading("compression", strain_rate=1.0, final_strain=0.012, stop_fraction=0.5)
    test = UniaxialTest(sp, loading, Numerics(damping=0.08), RunOutput(progress=False, every=200, snapshots=(0.0, 2e-3)))
    path = tmp_path_factory.mktemp("units") / "r.h5"
    return test.run(path), path, sp


def test_every_dataset_and_numeric_attribute_has_its_unit(run):
    _, path, _ = run
    with h5py.File(path, "r") as f:
        for name, ds in f["series"].items():
            assert ds.attrs.get("unit") == units.SERIES[name], name
        for g in f["snapshots"].values():
            assert set(g) and all(g[k].attrs["unit"] == units.SNAPSHOT[k] for k in g), list(g)
            assert json.loads(g.attrs["units"]) == {k: units.SNAPSHOT[k] for k in g.attrs if k != "units"}
        assert set(json.loads(f["breaks"].attrs["units"])) == set(f["breaks"].dtype.names)
        numeric = [k for k, v in f.attrs.items() if not isinstance(v, (str, bytes))]
        assert numeric and set(numeric) <= set(json.loads(f.attrs["units"])), numeric


def documented_units(section: str) -> dict:
    """name -> unit of a table in docs/results.md ('-' is dimensionless: '1')."""
    text = (ROOT / "docs" / "results.md").read_text().split(section, 1)[1].split("\n## ", 1)[0]
    found = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or not cells[0].startswith("`"):
            continue
        names = re.findall(r"`(\w+)", cells[0])
        given = [u.strip() for u in cells[1].split(",")]
        for i, name in enumerate(names):
            u = given[i] if len(given) == len(names) else given[0]
            found[name] = "1" if u == "-" else u
    return found


def test_the_docs_unit_columns_are_the_files_units():
    series = documented_units("## `/series/<name>`")
    assert series == units.SERIES
    snapshot = documented_units("## `/snapshots/NNNNN`")
    assert snapshot and snapshot == {k: units.SNAPSHOT[k] for k in snapshot}, snapshot


def test_the_summary_is_printed_with_units_and_one_sign_convention(run):
    summary, _, _ = run
    text = format_summary(summary)
    assert text.splitlines()[0].startswith("stresses and strains as magnitudes")
    assert re.search(r"young_modulus: \d\.\d\d GPa$", text, re.M), text
    assert re.search(r"peak_stress: \d+(\.\d+)? MPa$", text, re.M) and re.search(r"strain_at_peak: 0\.\d+ %$", text, re.M)
    assert re.search(r"timestep: \d+(\.\d+)? ns$", text, re.M), text


def test_the_file_says_where_it_came_from_and_reads_lazily(run):
    _, path, sp = run
    r = read_results(path)
    assert {"created", "command_line", "host", "cpu"} <= set(r.attrs)
    assert r.attrs["packing_sha256"] == packing_sha256(sp.scene)
    assert isinstance(r.snapshots, Snapshots) and len(r.snapshots) == 2
    assert r.snapshots[-1]["x"].shape == (sp.scene.n_particles, 3) and r.snapshots[0]["attrs"]["strain"] == 0.0
    df = r.to_dataframe()
    assert list(df.columns) == list(r.series) and len(df) == len(r.series["step"])
    assert df.attrs["units"]["stress"] == "Pa"


def test_a_slow_rate_is_not_shown_as_a_speed():
    """0.5 /s was printed "500 m/s" (milli per second, read as metres per second)."""
    assert units.shown("strain_rate", 0.5) == "0.5 /s"
    assert units.shown("strain_rate", 1e-3) == "0.001 /s"
    assert units.shown("particle_steps_per_s", 4.11e6) == "4.11 M/s"
