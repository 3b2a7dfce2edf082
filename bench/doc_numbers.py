"""Every number in a document's prose must be in the results files its header names:
    <!-- numbers from: bench/validation.json bench/results/paper.json ... -->
A number matches when some number of those files (a number, or one written in a string: a
generated finding, a quoted sentence), times one of SCALES (units: %, MPa, GPa,
mm, ...), rounds to it at the number of digits printed; the sign is free (docs print
magnitudes: a compressive strain -0.0015 reads 0.15 %).  Not numbers of the prose: code (fenced
and inline), HTML comments, link targets, a method's own definitions (its parameters, between
<!-- method --> and <!-- /method -->: they define what is measured, they are no result), and
the references of FREE (figure, equation,
section, issue and item numbers, 2D/3D, list numbering, dates).  Run:
    .venv/bin/python -m bench.doc_numbers docs/validation.md    # lists the numbers not found
"""
from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SCALES = (1.0, 100.0, 1e-3, 1e3, 1e-6, 1e6, 1e-9, 1e9, 1e-12, 1e4, 1e-2, 1e-4)
HEADER = re.compile(r"<!-- numbers from: (.*?) -->")
STRIP = [re.compile(p, re.S | re.M) for p in (
    r"<!-- method -->.*?<!-- /method -->", r"^```.*?^```", r"`[^`\n]*`", r"<!--.*?-->", r"\]\([^)]*\)", r"https?://\S+")]
FREE = [re.compile(p, re.M) for p in (
    r"\bFigs?\.\s*\d+[A-Za-z]?(?:\s*(?:[-–,]|and)\s*\d+[A-Za-z]?)*",
    r"\bEqs?\.\s*\(?\d+\)?(?:\s*[-–,]\s*\d+)*", r"\b[Ss]ections?\s+\d+(?:\.\d+)*",
    r"\b[Ii]ssues?\s+\d+", r"\b[Ii]tems?\s+\d+(?:\s*[-–,]\s*\d+)*", r"\b[123]D\b",
    r"^\s*\d+\.\s", r"^#+.*$", r"\b\d{4}-\d{2}-\d{2}(?:[T ]\d{2}:\d{2}(?::\d{2})?)?", r"\bstep \d+\b", r"\bseeds? \d+(?:\s*(?:,|and)\s*\d+)*")]
NUMBER = re.compile(r"(?<![\w.])(\d{1,3}(?:[ \u2009\u202f]\d{3})+(?:\.\d+)?|\d+(?:\.\d+)?(?:[eE][-+]?\d+)?)(?![\w])")


def sources(text: str) -> list[str]:
    m = HEADER.search(text)
    return m.group(1).split() if m else []


def _leaves(obj, out: list) -> None:
    if isinstance(obj, bool):
        return
    if isinstance(obj, (int, float)):
        out.append(abs(float(obj)))
    elif isinstance(obj, str):    # a generated finding, a quoted sentence: its numbers count
        out += [float(re.sub(r"[ \u2009\u202f]", "", m.group(1))) for m in NUMBER.finditer(obj)]
    elif isinstance(obj, dict):
        for v in obj.values():
            _leaves(v, out)
    elif isinstance(obj, list):
        for v in obj:
            _leaves(v, out)


def known_values(files: list[str]) -> np.ndarray:
    vals: list = []
    for rel in files:
        _leaves(json.loads((ROOT / rel).read_text()), vals)
    v = np.asarray([x for x in vals if np.isfinite(x)], float)
    return np.unique(np.concatenate([v * s for s in SCALES]))


def prose_numbers(text: str) -> list[tuple[int, str]]:
    """(line, token) of every number in the prose."""
    for pat in STRIP + FREE:
        text = pat.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
    out = []
    for i, line in enumerate(text.splitlines(), 1):
        out += [(i, m.group(1)) for m in NUMBER.finditer(line)]
    return out


def _matches(token: str, known: np.ndarray) -> bool:
    t = re.sub(r"[ \u2009\u202f]", "", token)
    value = float(t)
    if "e" in t.lower():
        tol = abs(value) * 5e-3
    else:
        decimals = len(t.split(".")[1]) if "." in t else 0
        tol = 0.5 * 10.0 ** -decimals * (1 + 1e-9) + abs(value) * 1e-12
    k = np.searchsorted(known, value)
    near = known[max(k - 1, 0): k + 1]
    return bool(len(near)) and bool(np.min(np.abs(near - value)) <= tol)


def missing(doc: str) -> list[tuple[int, str]]:
    """Numbers of the document ``doc`` (relative to the root) found in none of its files."""
    text = (ROOT / doc).read_text()
    files = sources(text)
    if not files:
        return [(0, "no '<!-- numbers from: ... -->' header")]
    absent = [f for f in files if not (ROOT / f).exists()]
    if absent:
        return [(0, f"results file {f} does not exist") for f in absent]
    known = known_values(files)
    return [(i, tok) for i, tok in prose_numbers(text) if not _matches(tok, known)]


def main(argv: list[str]) -> int:
    bad = 0
    for doc in argv:
        for line, tok in missing(doc):
            print(f"{doc}:{line}: {tok}")
            bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
