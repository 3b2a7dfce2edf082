"""The documents' numbers come from committed results files (issue 24): their generated tables
are what bench/docs.py makes of those files, and every number of their prose is in the files
their header names (bench/doc_numbers.py).  The checker itself is tested on a hand-made page."""
import subprocess
import sys

import pytest

from helpers import ROOT

sys.path.insert(0, str(ROOT))   # the benchmark suite: a package of the checkout (python -m bench.docs)
from bench import doc_numbers  # noqa: E402
from bench.docs import DOCS  # noqa: E402


def test_generated_tables_are_current():
    out = subprocess.run([sys.executable, "-m", "bench.docs", "--check"], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr


@pytest.mark.parametrize("doc", DOCS)
def test_every_number_of_a_document_is_in_its_results_files(doc):
    missing = doc_numbers.missing(doc)
    assert not missing, f"{doc}: numbers in no results file it names: " + ", ".join(
        f"line {i}: {t}" for i, t in missing[:40])


def test_the_checker_finds_a_number_that_is_in_no_file(tmp_path, monkeypatch):
    (tmp_path / "r.json").write_text('{"peak_stress": -10460000.0, "n_bonds": 12895, "strain": -0.00153}')
    (tmp_path / "d.md").write_text(
        "<!-- numbers from: r.json -->\n# Fig. 13 in 2D\n"
        "Peak 10.46 MPa at 0.153 % with 12 895 bonds (Fig. 4, Eq. 9), `lmpdem run --set a=7`.\n"
        "```\nlmpdem run 99\n```\nAnd 10.9 MPa.\n<!-- method -->Windows of 5 d50, 3 sd.<!-- /method --> 77 grains.\n")
    monkeypatch.setattr(doc_numbers, "ROOT", tmp_path)
    assert doc_numbers.missing("d.md") == [(7, "10.9"), (8, "77")]
