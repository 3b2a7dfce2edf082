"""The paper's micro-level analyses (Figs. 13-23) on its 2D one-phase cases at the paper's grain
counts (layer convention, docs/specimens.md: 3 996 grains in compression, 4 894 in tension),
with its boundaries (plates.model "grains") and the default law.

Each case is one `lmpdem run` with snapshots and a fluctuation window of 1000 steps (the
paper's), then `lmpdem analyze`; the numbers go to bench/results/micro.json (with each run's
summary, commands and provenance), the figures to docs/figures/micro_<mode>_*.png.  The runs
go through the package's study sweep (bench/tasks.py).  Run:
    .venv/bin/python -m bench.micro --run      # runs what is missing (out/micro), then collects
    .venv/bin/python -m bench.micro            # collects existing results only
"""
from __future__ import annotations

import argparse
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

from lmpdem.studies.definitions import LAYER

from . import compact_json, tasks
from .bench_env import ENV
from .provenance import recorded_beside

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT = ROOT / "out" / "micro"
FIGS = ROOT / "docs" / "figures"
RESULTS = HERE / "results" / "micro.json"
WINDOW = "output.fluctuation_window=1000"


def _snapshots(step: float, count: int) -> str:
    return "output.snapshots=[" + ", ".join(f"{k * step:.6g}" for k in range(count + 1)) + "]"


CASES = {
    # compression at 0.1 /s to the stop rule, snapshots every 0.02 % strain
    "compression": ("compression_2d.toml",
                    ["loading.strain_rate=0.1", *LAYER, _snapshots(2e-4, 20), WINDOW]),
    # tension at 0.01 /s to 0.06 % without the stop rule, snapshots every 0.002 %; outputs every
    # 500 steps (the default interval put half the breaks of the brittle failure in one: the
    # run's judge called it untrustworthy)
    "tension": ("tension_2d.toml",
                ["loading.strain_rate=0.01", *LAYER, "loading.stop_fraction=0", "loading.final_strain=0.0006",
                 _snapshots(2e-5, 30), WINDOW, "output.every=500"]),
}


def task(name: str):
    scene, sets = CASES[name]
    return tasks.task(OUT / f"{name}.h5", scene, sets, name)


def analyze_command(name: str) -> list:
    return ["lmpdem", "analyze", f"out/micro/{name}.h5", "-o", f"out/micro/{name}_an"]


def _shell(cmd: list) -> str:
    return " ".join(f"'{c}'" if " " in c else c for c in cmd)


def analyze(name: str) -> None:
    cmd = analyze_command(name)
    print("running", _shell(cmd), flush=True)
    with open(OUT / f"{name}.analyze.log", "w") as fo:
        subprocess.run([str(ROOT / ".venv" / "bin" / cmd[0])] + cmd[1:], cwd=ROOT, env=ENV, stdout=fo,
                       stderr=subprocess.STDOUT, check=True)


def collect() -> dict:
    from lmpdem.run.summary import summary

    rows = {}
    for name in CASES:
        an = OUT / f"{name}_an" / "analysis.json"
        if not an.exists():
            continue
        analysis = json.loads(an.read_text())
        rows[name] = {"command": "LMPDEM_CACHE=out/cache " + tasks.command(task(name)),
                      "analyze": _shell(analyze_command(name)), "provenance": recorded_beside(OUT / f"{name}.h5"),
                      "summary": summary(OUT / f"{name}.h5"), "analysis": analysis,
                      "derived": derived(analysis)}
        FIGS.mkdir(parents=True, exist_ok=True)
        for png in sorted((OUT / f"{name}_an").glob("micro_*.png")):
            _reduced_copy(png, FIGS / png.name.replace("micro_", f"micro_{name}_", 1))
    return rows


def derived(a: dict) -> dict:
    """The changes the paper reports (Fig. 15 in per cent of the start; Fig. 7 the void ratio's
    least and last values)."""
    c = a["cracks"]
    first, last = c["interactions_first_last"]
    efirst, elast = c["existing_interactions_first_last"]
    e = a["voids"]["e"]
    return {"interactions_change": last / first - 1.0, "existing_interactions_change": elast / efirst - 1.0,
            "void_ratio_min": min(e), "void_ratio_last": e[-1], "void_ratio_first": e[0],
            "snapshots": len(c["existing_interactions"]["strain"]),
            "vortices": [{"diameter_mm": v["diameter"] * 1e3, "rotation_deg": math.degrees(v["rotation"])}
                         for v in a["fluctuations"]["vortices"]]}


def _reduced_copy(src: Path, dst: Path) -> None:
    """The figure with 128 colours (a tenth of the bytes of the full-colour PNG)."""
    try:
        from PIL import Image
    except ImportError:
        shutil.copyfile(src, dst)
        return
    Image.open(src).convert("RGB").quantize(128).save(dst, optimize=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", action="store_true", help="run the cases whose analysis is missing")
    a = ap.parse_args()
    if a.run:
        todo = [n for n in CASES if not (OUT / f"{n}_an" / "analysis.json").exists()]
        states = tasks.run([task(n) for n in todo], record=True)
        for name in todo:
            if states[task(name)] == "complete":
                analyze(name)
    rows = collect()
    RESULTS.write_text(compact_json.dumps(rows))
    print(f"wrote {RESULTS.relative_to(ROOT)}: {', '.join(rows) or 'nothing yet'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
