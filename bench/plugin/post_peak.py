"""Speed before and after the peak: the 30 mm 3D cube (inputs/cube_3d_30mm.toml, about 3 500
spheres) compressed at 1 /s to 0.4 % strain, its exported deck run by `lmp` with this build of
the plugin and, interleaved, with another (--baseline SO).  After the peak a third of the bonds
are broken in shear or tension and go on as sliding contacts.

Not a test.  Run:  .venv/bin/python -m bench.plugin.post_peak [--repeat N] [--baseline SO]
Reported per run: the CPU time of steps 0-10 000 (before cracking) and 40 000-50 000 (after the
peak), the sliding bonds at 50 000 steps, the whole loop; the runs' thermo rows must agree
(the kernels are bit-identical)."""
import argparse
import re
import shutil
import subprocess
from pathlib import Path

from lmpdem.engine import runtime

from ..bench_env import ENV, ROOT

OUT = ROOT / "out" / "post_peak"
SETS = ["loading.strain_rate=1", "loading.stop_fraction=0", "output.progress=false"]
EXTRA = " cpu c_lmpdem_bond_tally[6]"    # CPU seconds, sliding bonds


def export() -> Path:
    deck = OUT / "deck"
    shutil.rmtree(deck, ignore_errors=True)
    subprocess.run([str(ROOT / ".venv" / "bin" / "lmpdem"), "export", "inputs/cube_3d_30mm.toml", "-o", str(deck)]
                   + [x for s in SETS for x in ("--set", s)], cwd=ROOT, env=ENV, check=True, capture_output=True)
    text = (deck / "in.lmpdem").read_text()
    text = re.sub(r"^(thermo_style custom .*)$", r"\1" + EXTRA, text, count=1, flags=re.M)
    (deck / "in.lmpdem").write_text(re.sub(r"^thermo \d+$", "thermo 5000", text, count=1, flags=re.M))
    return deck


def run(deck: Path, so: str, name: str) -> dict:
    d = OUT / name
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(deck, d)
    shutil.copy(so, d / "lmpdemplugin.so")
    subprocess.run([str(runtime.lmp_executable()), "-in", "in.lmpdem", "-log", "log.lammps", "-screen", "none"],
                   cwd=d, env=ENV, check=True)
    log = (d / "log.lammps").read_text()
    table = log.rsplit("\n   Step ", 1)[1].split("\nLoop time", 1)[0].splitlines()[1:]    # the loading run's
    rows = {int(r.split()[0]): r.split() for r in table}
    cpu = {s: float(r[-2]) for s, r in rows.items()}
    loop = float(re.findall(r"Loop time of ([0-9.eE+-]+)", log)[-1])
    return {"pre_s": cpu[10000] - cpu[0], "post_s": cpu[50000] - cpu[40000], "sliding": int(float(rows[50000][-1])),
            "loop_s": loop, "rows": [r[:-2] for r in rows.values()]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--baseline", default=None, help="another build of the plugin to compare")
    a = ap.parse_args()
    deck = export()
    builds = {"this build": str(runtime.plugin_path())}
    if a.baseline:
        builds["baseline"] = a.baseline
    results = {k: [] for k in builds}
    for i in range(a.repeat):
        for k, so in builds.items():
            results[k].append(run(deck, so, f"{k.replace(' ', '_')}_{i}"))
    first = next(iter(results.values()))[0]["rows"]
    for k, runs in results.items():
        assert all(r["rows"] == first for r in runs), f"{k}: thermo rows differ"
        print(f"{k:11s} steps 0-10k: " + " / ".join(f"{r['pre_s']:.2f}" for r in runs)
              + " s   40k-50k: " + " / ".join(f"{r['post_s']:.2f}" for r in runs)
              + f" s   loop: " + " / ".join(f"{r['loop_s']:.1f}" for r in runs)
              + f" s   sliding bonds at 50k: {runs[0]['sliding']}")


if __name__ == "__main__":
    main()
