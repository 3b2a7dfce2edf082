"""The paper's parametric studies for docs/paper_reproduction.md: runs `lmpdem study NAME` (full,
out/studies; --quick, out/studies_quick), then copies each study's JSON to
bench/results/studies[_quick]/ with the provenance of its run (commit, date, CPU) and its figure
to docs/figures/study_NAME[_quick].png.  Run:
    .venv/bin/python -m bench.studies --run [--quick] [--only NAME ...] [--values V,...]   # runs what is missing
    .venv/bin/python -m bench.studies [--quick]                            # copies what exists
"""
from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

from . import compact_json
from .bench_env import ENV
from .doc_tables import STUDIES
from .provenance import record_beside, recorded_beside

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def _paths(name: str, quick: bool) -> tuple[Path, Path, Path]:
    stem = f"{name}-quick" if quick else name
    out = ROOT / "out" / ("studies_quick" if quick else "studies")
    dest = HERE / "results" / ("studies_quick" if quick else "studies")
    return out / f"{stem}.json", dest / f"{stem}.json", out / f"{stem}.png"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", action="store_true")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", nargs="*", default=list(STUDIES))
    ap.add_argument("--values", help="run only these points of the study (lmpdem study --values)")
    a = ap.parse_args()
    for name in a.only:
        src, dest, png = _paths(name, a.quick)
        if a.run and not src.exists():
            record_beside(src)
            cmd = [str(ROOT / ".venv" / "bin" / "lmpdem"), "study", name, "-o", str(src.parent), "--jobs", "1"]
            cmd += (["--quick"] if a.quick else []) + (["--values", a.values] if a.values else [])
            subprocess.run(cmd, cwd=ROOT, env=ENV, check=True)
        if not src.exists():
            continue
        doc = json.loads(src.read_text())
        doc["provenance"] = recorded_beside(src)
        dest.parent.mkdir(parents=True, exist_ok=True)
        # the runs' files relative to the checkout they ran in (no machine's folders)
        dest.write_text(re.sub(r'"/[^"]*?/(out/studies[^"]*)"', r'"\1"', compact_json.dumps(doc)))
        if png.exists():
            fig = ROOT / "docs" / "figures" / f"study_{name.replace('-', '_')}{'_quick' if a.quick else ''}.png"
            shutil.copyfile(png, fig)
        print("copied", dest.relative_to(ROOT))
    return 0


if __name__ == "__main__":
    sys.exit(main())
