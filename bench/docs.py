"""The documents' tables, regenerated from the committed results files.

A document marks each generated table with a pair of comments,
    <!-- table: NAME -->
    ...
    <!-- /table -->
and NAME is one of TABLES below (a function of the results files).  Run:
    .venv/bin/python -m bench.docs            # rewrites the tables of every document in place
    .venv/bin/python -m bench.docs --check    # exits 1 naming the tables that are not current
tests/test_docs.py runs the check and also that every number of a document's prose is in the
results files its header names (<!-- numbers from: FILE ... -->).
"""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

DOCS = ("docs/validation.md", "docs/analysis.md", "docs/paper_reproduction.md", "docs/tests.md", "docs/cluster.md",
        "docs/calibration.md", "bench/report.md")
BLOCK = re.compile(r"(<!-- table: ([\w.-]+) -->\n)(.*?)(<!-- /table -->)", re.S)


def _tables() -> dict:
    from . import doc_tables

    return doc_tables.TABLES


def render(text: str) -> str:
    tables = _tables()

    def fill(m):
        name = m.group(2)
        if name not in tables:
            raise KeyError(f"unknown table {name!r} (bench/doc_tables.py TABLES)")
        return m.group(1) + tables[name]().rstrip("\n") + "\n" + m.group(4)

    return BLOCK.sub(fill, text)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="report stale tables, write nothing")
    a = ap.parse_args()
    stale = []
    for rel in DOCS:
        path = ROOT / rel
        text = path.read_text()
        new = render(text)
        if new != text:
            stale.append(rel)
            if not a.check:
                path.write_text(new)
    if a.check and stale:
        print("tables not current in: " + ", ".join(stale) + " (run .venv/bin/python -m bench.docs)")
        return 1
    print(("rewrote: " + ", ".join(stale)) if stale else "all tables current")
    return 0


if __name__ == "__main__":
    sys.exit(main())
