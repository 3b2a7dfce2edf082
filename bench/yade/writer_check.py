"""lmpdem against YADE 2023.02a through the YADE script writer (``lmpdem export-yade``), on one
small exported packing, to just past the peak: E, peak stress and broken bonds at the peak, with
lmpdem's run-to-run scatter from three runs whose time steps differ by 1 %.

    .venv/bin/python -m bench.yade.writer_check            # about 2 minutes on one core
    .venv/bin/python -m bench.yade.writer_check --overlap  # the packing as generated (see below)

The user's path, by the CLI: ``lmpdem export-packing`` writes the generated 2D packing (50 mm
prism, d 1-4 mm, V_I 0.9) with its bonds as a LAMMPS data file; every radius is scaled by 0.999 x
the smallest r0 / (R_A + R_B) of its bonds, so that no bonded pair overlaps (YADE deletes a bond
broken in tension, lmpdem by default keeps the pair as a contact from r0: on gap bonds the two
rules are the same law; bench/yade/failure.py); a scene imports that file with its bonds
(``[import] use_file_bonds``, ``specimen.bond_range`` = YADE's detection factor);
``lmpdem export-yade`` writes the YADE script, ``yade -n -x -j1`` runs it, ``lmpdem run`` runs the
scene at dt x 0.99, 1, 1.01.  ``--overlap`` keeps the generated radii (bonded pairs overlap) and
sets lmpdem's ``model.tension_break = "end"``, YADE's rule.  ``--strain-rate`` (default 1/s)
changes the loading rate.  Writes bench/yade/writer_check[_overlap][_rateR].json; the numbers
are discussed in bench/yade_writer.md.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
OUT = HERE / "out" / "writer"
LMPDEM = [sys.executable, "-m", "lmpdem.cli"]
DT_FACTORS = (1.0, 0.99, 1.01)   # lmpdem's own time step first: the others are set from it

BASE = """\
[specimen]
dimension = 2
width = 0.05
height = 0.05
{specimen}
[plates]
thickness = 2e-3

[grading]
d_min = 1e-3
d50 = 2e-3
d_max = 4e-3

[loading]
mode = "compression"
strain_rate = {rate!r}
final_strain = 0.006
stop_fraction = 0.8

[model]
damping = 0.08
{model}
[output]
progress = false
{more}"""


def sh(cmd) -> str:
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, cwd=OUT,
                       env={**os.environ, "OMP_NUM_THREADS": "1"})
    if p.returncode:
        raise SystemExit(f"failed ({p.returncode}): {' '.join(map(str, cmd))}\n{p.stderr[-3000:]}")
    return p.stdout


def gap_packing(src: Path, dst: Path) -> float:
    """Radii of ``src`` scaled so that no bonded pair overlaps; the factor."""
    from lmpdem.io.packing_files import write_lammps
    from lmpdem.model.scene import Scene
    from lmpdem.specimen.imported import read_lammps

    x, r, _, bonds = read_lammps(src, src.read_text())
    a, b = bonds[:, 0], bonds[:, 1]
    s = 0.999 * float(np.min(np.linalg.norm(x[a] - x[b], axis=1) / (r[a] + r[b])))
    write_lammps(dst, Scene(x, r * s, bonds=bonds, dimension=2), "bpm/sphere", f"radii x {s!r}")
    return s


def lmpdem_case(results: Path) -> dict:
    from lmpdem import read_results, summary

    s = summary(results)
    r = read_results(results)
    ip = int(np.argmax(np.abs(r.series["stress"])))
    return {"young_modulus": s["young_modulus"], "peak_stress": s["peak_stress"],
            "strain_at_peak": s["strain_at_peak"], "timestep": s["timestep"],
            "broken_at_peak": int(np.sum(r.breaks["step"] <= r.series["step"][ip])) if len(r.breaks) else 0,
            "wall_time_s": s["wall_time_s"], "steps": s["steps"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--overlap", action="store_true", help="generated radii, tension_break = end")
    ap.add_argument("--strain-rate", type=float, default=1.0, help="loading strain rate [1/s]")
    a = ap.parse_args(argv)
    from lmpdem.io.yade_script import read_yade_results

    OUT.mkdir(parents=True, exist_ok=True)
    fill = {"rate": a.strain_rate}
    (OUT / "base.toml").write_text(BASE.format(specimen="", model="", more="", **fill))
    sh(LMPDEM + ["export-packing", "base.toml", "-o", "packing.data"])
    if a.overlap:
        name, scale, specimen, model = "overlap", 1.0, "", 'tension_break = "end"\n'
        packing = "packing.data"
    else:
        name, packing = "gap", "packing_gap.data"
        scale = gap_packing(OUT / "packing.data", OUT / packing)
        specimen, model = f"bond_range = {1.0 / scale + 0.01!r}\n", ""
    more = f'[import]\nfile = "{packing}"\nuse_file_bonds = true\n'
    scene = OUT / f"{name}.toml"
    scene.write_text(BASE.format(specimen=specimen, model=model, more=more, **fill))
    print(sh(LMPDEM + ["export-yade", scene.name, "-o", f"yade_{name}/case.py"]))
    sh(["yade", "-n", "-x", "-j1", f"yade_{name}/case.py"])
    y = read_yade_results(OUT / f"yade_{name}" / "case.csv")
    y.pop("series")
    runs = {}
    for f in DT_FACTORS:
        h5 = OUT / f"{name}_dt{f}.h5"
        sets = [] if f == 1.0 else ["--set", f"model.timestep={runs['1.0']['timestep'] * f!r}"]
        sh(LMPDEM + ["run", scene.name, "-o", h5.name, "--json"] + sets)
        runs[str(f)] = lmpdem_case(h5)
        print(f, runs[str(f)], flush=True)
    keys = ("young_modulus", "peak_stress", "broken_at_peak")
    spread = {k: [min(r[k] for r in runs.values()), max(r[k] for r in runs.values())] for k in keys}
    ref = runs["1.0"]
    tag = ("_overlap" if a.overlap else "") + (f"_rate{a.strain_rate:g}" if a.strain_rate != 1.0 else "")
    out = {"command": ".venv/bin/python -m bench.yade.writer_check " + " ".join(argv if argv is not None else sys.argv[1:]),
           "strain_rate": a.strain_rate,
           "radius_scale": scale, "yade": y, "lmpdem": runs, "lmpdem_range": spread,
           "yade_over_lmpdem": {k: y[k] / ref[k] if ref[k] else None for k in keys},
           "yade_within_lmpdem_range": {k: spread[k][0] <= y[k] <= spread[k][1] for k in keys}}
    print(json.dumps({k: v for k, v in out.items() if k not in ("lmpdem",)}, indent=1))
    (HERE / f"writer_check{tag}.json").write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
