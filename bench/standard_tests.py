"""The standard tests of concrete beyond uniaxial (issue 27; docs/tests.md): each scene of
``SCENES`` run as it is (the splitting disc in 2D and 3D, the notched beam), plus the runs of
the hypotheses that docs/tests.md tests, into out/standard_tests/NAME.h5; their numbers (the
summary's, by shape) with the command of each, into bench/results/standard_tests.json, and the
figures docs/tests.md shows into docs/figures/tests/.  Run:
    .venv/bin/python -m bench.standard_tests --run [--jobs 2] [--only NAME ...] [--yade]   # runs, collects
    .venv/bin/python -m bench.standard_tests [--yade]                                        # collects
(--yade: the small disc's exported script run by YADE 2023.02a beside it, bench/yade/install.sh).
"""
from __future__ import annotations

import argparse
import os
import shutil
from pathlib import Path

from . import tasks
from .provenance import recorded_beside, write_result

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT = ROOT / "out" / "standard_tests"
FIGURES = ROOT / "docs" / "figures" / "tests"
# name -> (scene of inputs/, --set overrides, what it is)
CASES = {
    "splitting_2d": ("splitting_2d.toml", [], "the 2D splitting disc, D = 150 mm, b = D/12"),
    "splitting_2d_b25": ("splitting_2d.toml", ["specimen.strip_width=0.025"], "strips of D/6 (ASTM C496's 25 mm)"),
    "splitting_2d_rate003": ("splitting_2d.toml", ["loading.strain_rate=0.03"], "at 0.03 /s"),
    "splitting_3d": ("splitting_3d.toml", [], "the 3D splitting cylinder, D = 50 mm, t = 25 mm"),
    "bending_2d": ("bending_2d.toml", [], "the notched beam 320 x 80 mm, span 240 mm, notch 8 x 3 mm"),
    "bending_2d_seed2": ("bending_2d.toml", ["packing.seed=2"], "another packing"),
    "bending_3d": ("bending_3d.toml", [], "the 3D notched beam 120 x 30 x 20 mm, span 90 mm, notch 6 x 2 mm"),
    "bending_2d_notch16": ("bending_2d.toml", ["specimen.notch_depth=0.016"], "a notch 16 mm deep (a/H = 0.2)"),
    # f_sp against f_c / f_t: the cohesion C doubled raises f_c, not f_t (the disc centre: tension and compression)
    "splitting_2d_C280": ("splitting_2d.toml", ["material.cohesion=280e6"], "C = 280 MPa"),
    "compression_2d_C280": ("compression_2d.toml", ["loading.strain_rate=0.1", "material.cohesion=280e6"],
                            "compression, C = 280 MPa (as bench/validation.json's compression_2d_grains_r1e-1)"),
    "tension_2d_C280": ("tension_2d.toml", ["loading.strain_rate=0.01", "material.cohesion=280e6"],
                        "tension, C = 280 MPa (as bench/validation.json's tension_2d_grains_r1e-2)"),
    # the friction angle raises f_c through the shear criterion and the contacts of broken bonds
    "splitting_2d_mu45": ("splitting_2d.toml", ["material.friction_deg=45"], "mu = 45 deg"),
    "compression_2d_mu45": ("compression_2d.toml", ["loading.strain_rate=0.1", "material.friction_deg=45"],
                            "compression, mu = 45 deg"),
    "tension_2d_mu45": ("tension_2d.toml", ["loading.strain_rate=0.01", "material.friction_deg=45"],
                        "tension, mu = 45 deg"),
    # the packing: f_sp of one disc is one packing's
    "splitting_2d_seed2": ("splitting_2d.toml", ["packing.seed=2"], "another packing (seed 2)"),
    "splitting_2d_seed3": ("splitting_2d.toml", ["packing.seed=3"], "another packing (seed 3)"),
    # the size: the dog-bone's neck, where f_t is measured, is 60 mm wide
    "splitting_2d_D100": ("splitting_2d.toml", ["specimen.width=0.1", "specimen.height=0.1"], "D = 100 mm"),
    "splitting_2d_D60": ("splitting_2d.toml", ["specimen.width=0.06", "specimen.height=0.06"], "D = 60 mm"),
    "cyclic_quick": ("cyclic_compression_quick.toml", [], "cyclic compression of a 60 mm prism to strain targets"),
    # beside YADE (``yade_side_by_side``): a small disc the exported script runs in a minute
    "splitting_small": ("splitting_2d.toml", ["specimen.width=0.04", "specimen.height=0.04", "grading.d50=0.0015",
                                              "grading.d_max=0.003", "grading.volume_ratio=0.85",
                                              "loading.strain_rate=0.5"], "a 40 mm disc, d 1-3 mm, at 0.5 /s"),
}
YADE_STRAINS = (2e-4, 5e-4, 1e-3)   # the elastic branch, before the first break
# the direct tension of the same material and conventions (2D area convention, depth d50, the
# dog-bone's neck): bench/validation.json's three seeds
TENSION = ("bench/validation.json", "tension_2d_grains_r1e-2")
CONCRETE_F_C_OVER_F_T = 10.0   # about concrete's (the paper's experiments: 43 / 4.5 MPa)
# published values for normal concrete that docs/tests.md sets beside ours (issue 27's list)
PUBLISHED = {
    "f_sp_over_f_t": {"range": [1.0, 1.1], "source": "splitting over direct tensile strength of normal "
                      "concrete, as issue 27 states it"},
    "G_F_N_per_m": {"range": [100, 150], "source": "fracture energy of normal concrete (RILEM work of fracture)"},
    "fpz_width_mm": {"range": [2.5, 3.5], "source": "width of the localized zone in notched beams by DIC, "
                     "Skarzynski and Tejchman (the paper's ref. [52])"},
    "paper_dem_zone_width_mm": {"compression": [1.5, 3.0], "tension": [1.5, 2.5],
                                "source": "the paper's DEM, from the displacement jump (its Fig. 22)"},
}
KEYS = ("status_line", "n_particles", "n_bonds", "steps", "wall_time_s", "peak_stress", "strain_at_peak",
        "splitting_strength", "force_max", "fracture_energy", "fracture_energy_with_tail", "separated",
        "tail_force_fraction", "deflection_at_peak", "cmod_at_peak", "flexural_strength", "energy_balance_error",
        "n_broken_tension", "n_broken_shear", "young_modulus", "poisson_ratio", "volumetric_strain_at_peak", "cycle_peak_strain", "cycle_peak_stress",
        "cycle_unloading_modulus", "cycle_damage", "cycle_plastic_strain", "cycle_unloading_fit")
# figure of `lmpdem plot` -> the name docs/tests.md shows it under, per case
SHOWN = {"splitting_2d": {"cracks_1.png": "splitting_2d_cracks.png", "stress_strain.png": "splitting_2d_curve.png"},
         "splitting_3d": {"cracks_1.png": "splitting_3d_cracks.png"},
         "bending_2d": {"cracks_1.png": "bending_2d_cracks.png", "load_deflection.png": "bending_2d_load_deflection.png",
                        "load_cmod.png": "bending_2d_load_cmod.png", "strain_map.png": "bending_2d_strain_map.png"},
         "bending_3d": {"cracks_1.png": "bending_3d_cracks.png", "load_deflection.png": "bending_3d_load_deflection.png"},
         "bending_2d_seed2": {"cracks_1.png": "bending_2d_seed2_cracks.png",
                              "load_cmod.png": "bending_2d_seed2_load_cmod.png"},
         "cyclic_quick": {"loops.png": "cyclic_quick_loops.png"}}


def task(name: str):
    scene, sets, _ = CASES[name]
    return tasks.task(OUT / f"{name}.h5", scene, sets, "tension" if "tension" in scene else "compression")


def collect() -> dict:
    from lmpdem.analysis.fracture_plots import ligament_zones
    from lmpdem.analysis.plots import plot_all
    from lmpdem.analysis.readers import load
    from lmpdem.run.summary import json_safe, summary

    runs = {}
    for name, (scene, sets, what) in CASES.items():
        t = task(name)
        if not t.path.exists():
            continue
        s = summary(t.path)
        runs[name] = {"what": what, "command": tasks.command(t), "file": str(t.path.relative_to(ROOT)),
                      "made_by": recorded_beside(t.path), **{k: s[k] for k in KEYS if k in s}}
        if "fracture_energy" in s:   # a bending run: the localized zone across its ligament
            runs[name]["zones"] = zones = ligament_zones(load(t.path))
            runs[name]["crack"] = _crack(t.path, [z for z in zones if z["localized"]])
        if name in SHOWN:
            made = OUT / f"{name}_figures"
            plot_all(t.path, made)
            FIGURES.mkdir(parents=True, exist_ok=True)
            for src, dst in SHOWN[name].items():
                if (made / src).exists():
                    shutil.copyfile(made / src, FIGURES / dst)
    return json_safe({"runs": runs, "published": PUBLISHED, **_ratios(runs)})


def _crack(path, localized: list) -> dict:
    """Where the last localized zone crosses the ligament: x [m], its distance from the notch
    and the bending moment there over the mid-span's (a simply supported beam, a central load)."""
    from lmpdem.run.reader import read

    if not localized:
        return {}
    a = read(path).attrs
    length, span = float(a["scene"]["specimen"]["width"]), float(a["span"])
    x = localized[-1]["x"]
    moment = max(0.0, 1.0 - abs(x - 0.5 * length) / (0.5 * span))
    return {"x": x, "from_notch": abs(x - 0.5 * length), "moment_over_peak": moment}


def _ratios(runs: dict) -> dict:
    """f_sp over the direct tensile strength f_t of the same material and conventions
    (``TENSION``; the runs of another C or friction angle against their own), over three
    packing seeds, and beside it what a straight Mohr-Coulomb line through f_t and f_c gives at
    the disc's centre, where sigma_y = -3 sigma_x: f_sp = 1 / (1 / f_t + 3 / f_c)."""
    import json

    import numpy as np

    spreads = json.loads((ROOT / TENSION[0]).read_text())["spreads"]
    base = {"f_t": spreads[TENSION[1]]["peak_stress"]["values"][0],
            "f_c": spreads["compression_2d_grains_r1e-1"]["peak_stress"]["values"][0],
            "f_sp": runs.get("splitting_2d", {}).get("splitting_strength")}
    sets = {"C140": base}
    for tag in ("C280", "mu45"):
        if all(f"{k}_2d_{tag}" in runs for k in ("splitting", "compression", "tension")):
            sets[tag] = {"f_t": runs[f"tension_2d_{tag}"]["peak_stress"], "f_c": runs[f"compression_2d_{tag}"]["peak_stress"],
                         "f_sp": runs[f"splitting_2d_{tag}"]["splitting_strength"]}
    out = {}
    for name, v in sets.items():
        if v["f_sp"] is None:
            continue
        line = 1.0 / (1.0 / v["f_t"] + 3.0 / v["f_c"])
        out[name] = {**v, "f_c_over_f_t": v["f_c"] / v["f_t"], "f_sp_over_f_t": v["f_sp"] / v["f_t"],
                     "f_sp_mohr_coulomb": line, "f_sp_mohr_coulomb_over_f_t": line / v["f_t"]}
    per_run = {name: r["splitting_strength"] / base["f_t"] for name, r in runs.items()
               if "splitting_strength" in r and name.startswith("splitting_2d")}
    seeds = [runs[n]["splitting_strength"] for n in ("splitting_2d", "splitting_2d_seed2", "splitting_2d_seed3")
             if n in runs]
    f_t_mean = spreads[TENSION[1]]["peak_stress"]["mean"]
    over_seeds = {"f_sp": seeds, "mean": float(np.mean(seeds)), "sd": float(np.std(seeds, ddof=1)) if len(seeds) > 1 else None,
                  "f_t_mean": f_t_mean, "mean_over_f_t_mean": float(np.mean(seeds)) / f_t_mean,
                  "over_f_t_mean": [v / f_t_mean for v in seeds]} if seeds else {}
    concrete = CONCRETE_F_C_OVER_F_T
    return {"tension": {"run": TENSION[1], "file": TENSION[0], "compression_run": "compression_2d_grains_r1e-1"},
            "strength_ratios": out, "f_sp_over_f_t": per_run, "splitting_seeds": over_seeds,
            "mohr_coulomb_line_for_concrete": {"f_c_over_f_t": concrete, "f_sp_over_f_t": 1.0 / (1.0 + 3.0 / concrete)}}


def yade_side_by_side() -> dict:
    """The exported YADE script of case splitting_small run by YADE on one core beside its
    lmpdem run: the stress at ``YADE_STRAINS`` (the elastic branch) and the strain and stress at
    the output before the first bond breaks in each (YADE's intact-bond count, lmpdem's break
    log).  After the first breaks the codes part (export-yade's note on model.tension_break),
    and YADE's plate force, read at single steps, swings to twice the stress of the branch."""
    import subprocess

    import numpy as np

    from lmpdem.io.yade_script import read_yade_series
    from lmpdem.run.reader import read

    t = task("splitting_small")
    script, csv = OUT / "yade" / "splitting_small.py", OUT / "yade" / "splitting_small.csv"
    scene, sets, _ = CASES["splitting_small"]
    sets = [f"--set={x}" for x in sets]
    subprocess.run([str(ROOT / ".venv" / "bin" / "lmpdem"), "export-yade", f"inputs/{scene}", "-o", str(script),
                    *sets], cwd=ROOT, check=True, capture_output=True)
    subprocess.run(["yade", "-n", "-x", "-j1", str(script), str(csv)], cwd=ROOT, check=True, capture_output=True,
                   env={**os.environ, "OMP_NUM_THREADS": "1"})
    ys, r = read_yade_series(csv)["series"], read(t.path)
    a = r.series
    yi = int(np.argmax(ys["intact_bonds"] < ys["intact_bonds"][0])) - 1   # the output before the first break
    ai = int(np.searchsorted(a["step"], r.breaks["step"].min())) - 1

    def at(s, e):
        return float(np.interp(e, -s["strain"], -s["stress"]))

    return {"command": f"yade -n -x -j1 {script.relative_to(ROOT)} {csv.relative_to(ROOT)}",
            "export": f"lmpdem export-yade inputs/{scene} -o {script.relative_to(ROOT)} {' '.join(sets)}",
            "yade": read_yade_series(csv)["yade"], "strains": list(YADE_STRAINS),
            "stress_yade": [at(ys, e) for e in YADE_STRAINS], "stress_lmpdem": [at(a, e) for e in YADE_STRAINS],
            "before_first_break_yade": {"strain": float(abs(ys["strain"][yi])), "stress": float(abs(ys["stress"][yi]))},
            "before_first_break_lmpdem": {"strain": float(abs(a["strain"][ai])), "stress": float(abs(a["stress"][ai]))}}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", action="store_true", help="run the cases not complete first")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--only", nargs="*", choices=list(CASES), help="run only these cases")
    ap.add_argument("--yade", action="store_true", help="also run case splitting_small in YADE beside it")
    a = ap.parse_args(argv)
    if a.run:
        tasks.run([task(n) for n in (a.only or CASES)], a.jobs, record=True)
    doc = collect()
    if a.yade:
        doc["yade_splitting_small"] = yade_side_by_side()
    write_result("standard_tests", doc)


if __name__ == "__main__":
    main()
