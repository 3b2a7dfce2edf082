"""The paper's headline 2D one-phase runs (section 3): compression and tension, side by side with
the paper's E, f_c, f_t, peak strains and energy shares.

Each run is a named scene file plus `--set` overrides, run by the `lmpdem` CLI into
out/validation/NAME.h5 (packings cached in out/cache).  Collects the summaries into
bench/validation.json and draws docs/figures/validation_*.png.  Run:
    .venv/bin/python bench/validation.py --run            # runs what is missing, then collects
    .venv/bin/python bench/validation.py                  # collects existing results only
    .venv/bin/python bench/validation.py --run --only tension_2d_r1e-2
"""
import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

from lmpdem.results import first_peak, read, summary  # noqa: E402

OUT = ROOT / "out" / "validation"
FIGS = ROOT / "docs" / "figures"
# the paper's one-layer convention reproduced by counts (docs/specimens.md): sphere volume over
# a 3.2 mm layer, stress over the same depth
LAYER = ["specimen.measure_2d=layer", "specimen.layer_depth=0.0032", "output.depth_2d=0.0032"]
RUNS = {
    "compression_2d_r1e-1": ("inputs/compression_2d.toml", ["loading.strain_rate=0.1"]),
    "compression_2d_r1e-2": ("inputs/compression_2d.toml", ["loading.strain_rate=0.01"]),
    "compression_2d_layerB_r1e-1": ("inputs/compression_2d.toml", ["loading.strain_rate=0.1"] + LAYER),
    # YADE's literal tension rule: an overlapping pair is handed to the contact law at once
    "compression_2d_end_r1e-1": ("inputs/compression_2d.toml",
                                 ["loading.strain_rate=0.1", "model.tension_break=end",
                                  "loading.final_strain=0.001"]),
    "tension_2d_r1e-1": ("inputs/tension_2d.toml", ["loading.strain_rate=0.1"]),
    "tension_2d_r1e-2": ("inputs/tension_2d.toml", ["loading.strain_rate=0.01"]),
    "tension_2d_r1e-3": ("inputs/tension_2d.toml", []),                  # the paper's rate
    "tension_2d_layerB_r1e-2": ("inputs/tension_2d.toml", ["loading.strain_rate=0.01"] + LAYER),
}
PAPER = {"E": 30e9, "f_c": 43e6, "f_t": 4.5e6, "strain_peak_c": 1.5e-3, "strain_peak_t": 1.5e-4,
         "shares_peak_c": {"elastic": 0.60, "plastic": 0.03, "damping": 0.15}}


def command(name):
    scene, sets = RUNS[name]
    cmd = [str(ROOT / ".venv" / "bin" / "lmpdem"), "run", scene, "-o", str(OUT / f"{name}.h5"),
           "--json", "--set", "output.progress=false"]
    for s in sets:
        cmd += ["--set", s]
    return cmd


def run(name):
    OUT.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, LMPDEM_CACHE=str(ROOT / "out" / "cache"))
    with open(OUT / f"{name}.json", "w") as fo, open(OUT / f"{name}.log", "w") as fe:
        subprocess.run(command(name), cwd=ROOT, env=env, stdout=fo, stderr=fe, check=True)


def shares(series, i):
    W = series["W"][i]
    return {"elastic": series["E_elastic"][i] / W, "kinetic": series["dE_kin"][i] / W,
            "friction": series["D_friction"][i] / W, "damping": series["D_damping"][i] / W,
            "broken": series["D_broken"][i] / W}


def collect(names):
    rows = {}
    for name in names:
        path = OUT / f"{name}.h5"
        if not path.exists():
            continue
        d = summary(path)
        r = read(path)
        d["energy_shares_at_first_peak"] = shares(r.series, first_peak(r.series["stress"]))
        d["command"] = " ".join(["lmpdem"] + command(name)[1:])
        d["coordination_initial"] = float(r.series["coordination"][0])
        d["depth_2d"] = float(r.attrs["depth_2d"])
        rows[name] = d
    return rows


def figures(rows):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    FIGS.mkdir(parents=True, exist_ok=True)
    for mode, sign in (("compression", -1.0), ("tension", 1.0)):
        fig, ax = plt.subplots(figsize=(6, 4.2))
        for name in rows:
            if not name.startswith(mode):
                continue
            s = read(OUT / f"{name}.h5").series
            ax.plot(sign * s["strain"] * 100, sign * s["stress"] / 1e6, lw=1.2, label=name)
        peak = PAPER["f_c"] if mode == "compression" else PAPER["f_t"]
        strain = PAPER["strain_peak_c"] if mode == "compression" else PAPER["strain_peak_t"]
        ax.plot([strain * 100], [peak / 1e6], "k*", ms=12, label="paper: peak (V_I = 90 %)")
        ax.plot([0, peak / PAPER["E"] * 100], [0, peak / 1e6], "k:", label="paper: E = 30 GPa")
        ax.set_xlabel(f"{'compressive' if sign < 0 else 'tensile'} strain [%]")
        ax.set_ylabel("stress [MPa]")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(FIGS / f"validation_{mode}.png", dpi=100)
        plt.close(fig)


def markdown(rows):
    """The two tables of docs/validation.md."""
    head = ("| run | grains | z0 | depth | rate [1/s] | E [GPa] | first peak [MPa] | at [%] | "
            "peak [MPa] | at [%] | breaks T/S | shares at first peak: elastic / damping / "
            "friction / broken / kinetic | balance err | wall [s] |")
    out = [head, "|" + "---|" * (head.count("|") - 1)]
    for name, d in rows.items():
        sh = d["energy_shares_at_first_peak"]
        shares_txt = (f"{sh['elastic']:.3f} / {sh['damping']:.3f} / {sh['friction']:.3f} / "
                      f"{sh['broken']:.3f} / {sh['kinetic']:.3f}")
        if d["energy_balance_error"] > 0.02:
            shares_txt = "not meaningful (energy created, see below)"
        out.append(
            f"| {name} | {d['n_particles']} | {d['coordination_initial']:.2f} | "
            f"{d['depth_2d'] * 1e3:g} mm | {d['strain_rate']:g} | {d['young_modulus'] / 1e9:.1f} | "
            f"{d['first_peak_stress'] / 1e6:.2f} | {abs(d['strain_at_first_peak']) * 100:.4f} | "
            f"{d['peak_stress'] / 1e6:.2f} | {abs(d['strain_at_peak']) * 100:.4f} | "
            f"{d['n_broken_tension']}/{d['n_broken_shear']} | "
            f"{shares_txt} | {d['energy_balance_error']:.1e} | {d['wall_time_s']:.0f} |")
    out += ["", "| run | E x depth [N/m] | first peak x depth [N/m] | peak x depth [N/m] |",
            "|---|---|---|---|"]
    for name, d in rows.items():
        t = d["depth_2d"]
        out.append(f"| {name} | {d['young_modulus'] * t:.3g} | {d['first_peak_stress'] * t:.3g} | "
                   f"{d['peak_stress'] * t:.3g} |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", action="store_true", help="run the cases whose results are missing")
    ap.add_argument("--markdown", action="store_true", help="print the tables of docs/validation.md")
    ap.add_argument("--only", nargs="*", choices=sorted(RUNS), help="restrict to these cases")
    a = ap.parse_args()
    names = a.only or list(RUNS)
    if a.run:
        for name in names:
            if not (OUT / f"{name}.h5").exists() or not summary(OUT / f"{name}.h5").get("complete"):
                print("running", " ".join(command(name)), flush=True)
                run(name)
    rows = collect(list(RUNS))
    (HERE / "validation.json").write_text(json.dumps({"paper": PAPER, "runs": rows}, indent=1))
    figures(rows)
    if a.markdown:
        print(markdown(rows))
    for name, d in rows.items():
        print(f"{name:30s} E {d['young_modulus'] / 1e9:6.2f} GPa  first peak "
              f"{d['first_peak_stress'] / 1e6:6.2f} MPa at {abs(d['strain_at_first_peak']) * 100:.4f} %"
              f"  peak {d['peak_stress'] / 1e6:6.2f} MPa at {abs(d['strain_at_peak']) * 100:.4f} %"
              f"  breaks {d['n_broken_tension']}/{d['n_broken_shear']}  {d['wall_time_s']:.0f} s"
              f"  {'complete' if d['complete'] else 'INCOMPLETE'}")


if __name__ == "__main__":
    main()
