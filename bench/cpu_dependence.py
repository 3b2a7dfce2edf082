"""Was it the CPU or the code?  (issue 24, item 1: the documented 2D runs of 2026-12-15 held
12 895 bonds in the tension dog-bone at the paper's counts; a rerun gives 12 887.)

Packs one scene with the code of given commits (git worktrees; default 7fef264, the commit of
those documented runs, before lmpdem.portable, and de2ae33, before the settling's contact
classes and neighbour collections went through lmpdem.portable) and with this checkout's code,
each with NumPy's native kernels and with its optional CPU features switched off
(NPY_DISABLE_CPU_FEATURES, as on a CPU without AVX-512), and records the bond count and a
SHA-256 of positions and radii of each.  Writes bench/results/cpu_dependence.json.  Run:
    .venv/bin/python -m bench.cpu_dependence [--commits 7fef264 de2ae33]   # 6 packings of 1 min
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from lmpdem.studies.definitions import LAYER

from .provenance import write_result

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

SCENE = ("inputs/tension_2d.toml", ["loading.strain_rate=0.01", *LAYER, "plates.model=grains"])
NO_FEATURES = "X86_V3 X86_V4 AVX512_ICL"
PACK = ("import hashlib, json, sys; from lmpdem.io import scenefile; "
        "from lmpdem.specimen.builder import build_specimen; "
        "sp = build_specimen(scenefile.load(sys.argv[1], sys.argv[2:]).specimen_spec()); sc = sp.scene; "
        "print(json.dumps({'n_particles': int(sp.stats['n_particles']), 'n_bonds': int(sp.stats['n_bonds']), "
        "'sha256': hashlib.sha256(sc.positions.tobytes() + sc.radii.tobytes()).hexdigest()}))")


def pack(code_root: Path, features_off: bool) -> dict:
    env = dict(os.environ, PYTHONPATH=str(code_root), LMPDEM_CACHE=tempfile.mkdtemp(prefix="lmpdem-cpu-"))
    if features_off:
        env["NPY_DISABLE_CPU_FEATURES"] = NO_FEATURES
    out = subprocess.run([sys.executable, "-c", PACK, SCENE[0], *SCENE[1]], cwd=code_root, env=env,
                         capture_output=True, text=True, check=True)
    shutil.rmtree(env["LMPDEM_CACHE"], ignore_errors=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _both(rows: dict, label: str, code: Path) -> None:
    for off in (False, True):
        key = f"{label}, {'NumPy optional CPU features off' if off else 'NumPy native kernels'}"
        rows[key] = pack(code, off)
        print(key, rows[key], flush=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--commits", nargs="*", default=["7fef264", "de2ae33"])
    a = ap.parse_args()
    rows = {}
    for commit in a.commits:
        tree = Path(tempfile.mkdtemp(prefix="lmpdem-old-"))
        subprocess.run(["git", "worktree", "add", "--detach", "-f", str(tree), commit], cwd=ROOT, check=True,
                       capture_output=True)
        try:
            # the old code loads the plugin from its own folder (the settling uses no plugin style)
            for name in ("lmpdemplugin.so", "lmpdemplugin.so.sha256"):
                shutil.copy(ROOT / "lmpdem" / "_lib" / name, tree / "lmpdem" / "_lib")
            _both(rows, commit, tree)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT, capture_output=True)
    _both(rows, "this checkout", ROOT)
    scene = " ".join([SCENE[0]] + [f"--set {s}" for s in SCENE[1]])
    write_result("cpu_dependence", {"question": "CPU or code: the documented tension_2dL run held 12895 bonds, "
                                    "a rerun 12887", "scene": scene, "disabled_features": NO_FEATURES, "packings": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())
