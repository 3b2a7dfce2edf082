"""The paper's headline one-phase runs (section 3) beside its statements: 2D compression and
tension at both packing conventions and the 30 mm 3D cube, for every plate model, and the
bond-range (lambda) study.

Each run is a named scene file plus `--set` overrides, run by the package's study sweep
(bench/tasks.py: one `lmpdem run` each) into out/validation/NAME.h5 (packings cached in
out/cache), with its provenance beside it.  Collects the summaries into bench/validation.json
and draws docs/figures/validation_*.png.  Run:
    .venv/bin/python -m bench.validation --run [--jobs 2]   # runs what is missing, then collects
    .venv/bin/python -m bench.validation                    # collects existing results only
    .venv/bin/python -m bench.validation --run --only tension_2d_grains_r1e-2
    .venv/bin/python -m bench.validation --markdown         # the tables of docs/validation.md
"""
import argparse
from pathlib import Path

import numpy as np

from lmpdem.run.reader import read
from lmpdem.run.summary import first_peak, summary
from lmpdem.studies.definitions import LAYER   # the paper's counts: docs/specimens.md

from . import compact_json, tasks
from .provenance import recorded_beside

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT = ROOT / "out" / "validation"
FIGS = ROOT / "docs" / "figures"
TENSION_3D = ["loading.mode=tension", "loading.final_strain=0.002", "model.damping=0.1"]
PLATES = ("grains", "rigid", "wall")
SEEDS = (2, 3)
# 2D reaches the paper's bond coordination z = 5-6 by lambda 1.1, 3D its z = 11 near 1.4
LAMBDAS = {"2dL": (1.0, 1.1, 1.2, 1.3), "3d": (1.0, 1.1, 1.2, 1.3, 1.4)}


def _runs() -> dict:
    runs = {}
    for plates in PLATES:
        p = [f"plates.model={plates}"]
        runs[f"compression_2d_{plates}_r1e-1"] = ("compression_2d.toml", ["loading.strain_rate=0.1"] + p)
        runs[f"compression_2dL_{plates}_r1e-1"] = ("compression_2d.toml",
                                                   ["loading.strain_rate=0.1", *LAYER, *p])
        runs[f"compression_3d_{plates}_r1e-1"] = ("cube_3d_30mm.toml", p)
        if plates != "wall":   # platens do not pull
            runs[f"tension_2d_{plates}_r1e-2"] = ("tension_2d.toml", ["loading.strain_rate=0.01"] + p)
            runs[f"tension_2dL_{plates}_r1e-2"] = ("tension_2d.toml",
                                                   ["loading.strain_rate=0.01", *LAYER, *p])
            runs[f"tension_3d_{plates}_r1e-1"] = ("cube_3d_30mm.toml", TENSION_3D + p)
    # the packing spread of the 2D headline runs: the same scene with packing seeds 2 and 3
    for base in ("compression_2d_grains_r1e-1", "compression_2dL_grains_r1e-1",
                 "tension_2d_grains_r1e-2", "tension_2dL_grains_r1e-2"):
        for seed in SEEDS:
            runs[f"{base}_seed{seed}"] = (runs[base][0], runs[base][1] + [f"packing.seed={seed}"])
    # rate checks of the default: compression at 1e-2 /s, tension at the paper's 1e-3 /s
    runs["compression_2d_grains_r1e-2"] = ("compression_2d.toml", ["loading.strain_rate=0.01"])
    runs["tension_2d_grains_r1e-3"] = ("tension_2d.toml", [])
    # YADE's literal tension rule: an overlapping pair is handed to the contact law at once
    runs["compression_2d_grains_end_r1e-1"] = ("compression_2d.toml",
                                               ["loading.strain_rate=0.1", "model.tension_break=end",
                                                "loading.final_strain=0.001"])
    return runs


def _lambda_runs() -> dict:
    """Bond range lambda (specimen.bond_range) on the paper's 2D counts and on the 3D cube."""
    runs = {}
    for lam in LAMBDAS["2dL"]:
        b = [f"specimen.bond_range={lam}"]
        runs[f"lambda{lam:.1f}_compression_2dL"] = ("compression_2d.toml",
                                                    ["loading.strain_rate=0.1", *LAYER, *b])
        runs[f"lambda{lam:.1f}_tension_2dL"] = ("tension_2d.toml",
                                                ["loading.strain_rate=0.01", *LAYER, *b])
    for lam in LAMBDAS["3d"]:
        b = [f"specimen.bond_range={lam}"]
        runs[f"lambda{lam:.1f}_compression_3d"] = ("cube_3d_30mm.toml", b)
        runs[f"lambda{lam:.1f}_tension_3d"] = ("cube_3d_30mm.toml", TENSION_3D + b)
    return runs


RUNS = _runs()
LAMBDA_RUNS = _lambda_runs()
ALL = {**RUNS, **LAMBDA_RUNS}
PAPER = {"E": 30e9, "f_c": 43e6, "f_t": 4.5e6, "strain_peak_c": 1.5e-3, "strain_peak_t": 1.5e-4,
         "shares_peak_c": {"elastic": 0.60, "plastic": 0.03, "damping": 0.15},
         "coordination": {"2": "5-6", "3": 11}}


def _mode(name: str) -> str:
    return "compression" if name.startswith("compression") or "_compression" in name else "tension"


def task(name):
    scene, sets = ALL[name]
    return tasks.task(OUT / f"{name}.h5", scene, sets, _mode(name))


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
        ip = int(np.argmax(np.abs(r.series["stress"])))
        d["work_at_peak"] = float(r.series["W"][ip])
        d["command"] = tasks.command(task(name))
        d["coordination_initial"] = float(r.series["coordination"][0])
        d["bond_coordination_specimen"] = float(r.attrs["specimen_stats"]["coordination_bonds_specimen"])
        d["depth_2d"] = float(r.attrs["depth_2d"])
        d["gauge_length"] = float(r.attrs["gauge_length"])
        d["plate_thickness"] = float(r.attrs["plate_thickness"])
        d["plates"] = r.attrs.get("plates", "")
        d["file"] = str(path.relative_to(ROOT))
        d["provenance"] = recorded_beside(path)
        rows[name] = d
    return rows


QUANTITIES = ("young_modulus", "peak_stress", "strain_at_peak", "first_peak_stress")


def spreads(rows: dict) -> dict:
    """Mean, sample standard deviation and spread ((max - min) / mean) over the packing seeds of
    each seeded run (seed 1 is the run without the suffix)."""
    out = {}
    for base in sorted({n.rsplit("_seed", 1)[0] for n in rows if "_seed" in n}):
        runs = [rows[n] for n in [base] + [f"{base}_seed{k}" for k in SEEDS] if rows.get(n, {}).get("complete")]
        if len(runs) < 2:
            continue
        out[base] = {"seeds": len(runs)}
        for q in QUANTITIES:
            v = np.abs([r[q] for r in runs])
            out[base][q] = {"values": v.tolist(), "mean": float(v.mean()), "std": float(v.std(ddof=1)),
                            "spread": float(np.ptp(v) / v.mean()), "cv": float(v.std(ddof=1) / v.mean())}
    return out


def conventions(rows: dict) -> dict:
    """The 2D grain-plate pair (compression, tension) of each packing convention under the
    paper's conventions: f_t over the neck and over the end width, f_c/f_t both ways, the
    ratio of the plates' work up to the two peaks (no area changes it), E over other depths."""
    out = {}
    for case in ("2d", "2dL"):
        c, t = rows.get(f"compression_{case}_grains_r1e-1"), rows.get(f"tension_{case}_grains_r1e-2")
        if not (c and t and c.get("complete") and t.get("complete")):
            continue
        f_c, neck, end = c["peak_stress"], t.get("peak_stress_over_neck"), t.get("peak_stress_over_end")
        depth = c["depth_2d"]
        out[case] = {"f_c": f_c, "f_t_neck": neck, "f_t_end": end, "f_c_over_f_t_neck": f_c / neck,
                     "f_c_over_f_t_end": f_c / end, "work_ratio_at_peaks": c["work_at_peak"] / t["work_at_peak"],
                     "E": c["young_modulus"], "depth": depth, "E_times_depth": c["young_modulus"] * depth,
                     "E_over_1mm": c["young_modulus"] * depth / 1e-3, "E_over_d50": c["young_modulus"] * depth / 2e-3,
                     "depth_for_paper_E": c["young_modulus"] * depth / PAPER["E"],
                     "strain_at_peak_c": abs(c["strain_at_peak"]), "strain_at_peak_t": abs(t["strain_at_peak"]),
                     "shares_c": c["energy_shares_at_peak"], "shares_c_yade": c.get("energy_shares_yade_at_peak"),
                     "shares_t": t["energy_shares_at_peak"], "shares_t_yade": t.get("energy_shares_yade_at_peak")}
    return out


def seeded(conv: dict, sp: dict) -> None:
    """f_c/f_t of the means over the packing seeds, beside seed 1's (the neck-to-end ratio of
    areas from seed 1's tension run: the same outline for every seed)."""
    for case, c in conv.items():
        cs, ts = sp.get(f"compression_{case}_grains_r1e-1"), sp.get(f"tension_{case}_grains_r1e-2")
        if cs and ts:
            f_c, f_t = cs["peak_stress"]["mean"], ts["peak_stress"]["mean"]
            end_over_neck = c["f_t_end"] / c["f_t_neck"]
            c.update(f_c_over_f_t_neck_seed_mean=f_c / f_t, f_c_over_f_t_end_seed_mean=f_c / (f_t * end_over_neck))


def _curve(name):
    s = read(OUT / f"{name}.h5").series
    sign = -1.0 if _mode(name) == "compression" else 1.0
    return sign * s["strain"] * 100, sign * s["stress"] / 1e6


def figures(rows):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    FIGS.mkdir(parents=True, exist_ok=True)
    styles = {"grains": "C0-", "rigid": "C3--", "wall": "C2-."}
    for mode in ("compression", "tension"):
        fig, axes = plt.subplots(1, 3, figsize=(13, 4))
        for ax, case, title in zip(axes, ("2d", "2dL", "3d"),
                                   ("2D, area convention", "2D, the paper's counts (layer)",
                                    "3D, 30 mm cube")):
            for name in rows:
                parts = name.split("_")
                if parts[0] != mode or parts[1] != case or len(parts) != 4:
                    continue
                e, s = _curve(name)
                ax.plot(e, s, styles[parts[2]], lw=1.2, label=f"{parts[2]} ({parts[3][1:]} /s)")
            if case != "3d":
                peak = PAPER["f_c"] if mode == "compression" else PAPER["f_t"]
                strain = PAPER["strain_peak_c"] if mode == "compression" else PAPER["strain_peak_t"]
                ax.axvline(strain * 100, color="k", ls=":", lw=1, label="paper: strain at peak")
                ax.plot([strain * 100], [peak / 1e6], "k*", ms=10, label="paper: peak stress")
            ax.set_title(title, fontsize=9)
            ax.set_xlabel(f"{'compressive' if mode == 'compression' else 'tensile'} strain [%]")
            ax.set_ylabel("stress [MPa]")
            ax.legend(fontsize=7)
            ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(FIGS / f"validation_{mode}.png", dpi=100)
        plt.close(fig)
    crack_figure(rows, plt)
    lambda_figure(rows, plt)


def draw_breaks(ax, b, dogbone: bool, ms: float) -> None:
    """Broken bonds where they broke [mm] on a 2D specimen's outline: tension red, shear blue."""
    for code, col in ((1, "r"), (2, "b")):
        sel = b["mode"] == code
        ax.plot(b["x"][sel] * 1e3, b["y"][sel] * 1e3, ".", color=col, ms=ms)
    ax.set_aspect("equal")
    ax.set_xlim(0, 100)
    ax.set_ylim(0, 150 if dogbone else 100)


def crack_figure(rows, plt):
    """Broken bonds at the end of each 2D run (2D, area convention): tension breaks red, shear
    blue; one panel per plate model and mode."""
    names = [n for n in (f"compression_2d_{p}_r1e-1" for p in PLATES) if n in rows] + \
        [n for n in (f"tension_2d_{p}_r1e-2" for p in PLATES[:2]) if n in rows]
    if not names:
        return
    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names), 3.9))
    for ax, name in zip(np.atleast_1d(axes), names):
        r = read(OUT / f"{name}.h5")
        draw_breaks(ax, r.breaks, name.startswith("tension"), 2.5)
        ax.set_title(f"{name}\n{len(r.breaks)} breaks, end strain {abs(r.series['strain'][-1]) * 100:.3f} %",
                     fontsize=7)
        ax.tick_params(labelsize=6)
    fig.tight_layout()
    fig.savefig(FIGS / "validation_cracks.png", dpi=110)
    plt.close(fig)


def lambda_figure(rows, plt):
    if not any(n.startswith("lambda") for n in rows):
        return
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.8))
    for ax, case in zip(axes, ("compression_2dL", "tension_2dL", "compression_3d", "tension_3d")):
        for lam in LAMBDAS[case.split("_")[1]]:
            name = f"lambda{lam:.1f}_{case}"
            if name in rows:
                e, s = _curve(name)
                ax.plot(e, s, lw=1.1, label=f"lambda {lam:.1f} (z {rows[name]['bond_coordination_specimen']:.1f})")
        ax.set_title(case, fontsize=9)
        ax.set_xlabel("strain [%]")
        ax.set_ylabel("stress [MPa]")
        ax.legend(fontsize=6)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(FIGS / "validation_lambda.png", dpi=100)
    plt.close(fig)


def _shape(d):
    p = d["post_peak"]
    soft = p["softened_over_peak_strain"]
    return f"{p['rehardening']:.2f} / {soft:.2f}" if np.isfinite(soft) else f"{p['rehardening']:.2f} / -"


def markdown(rows, names):
    """Tables of docs/validation.md for the given runs."""
    head = ("| run | plates | grains | z0 | depth | rate [1/s] | E [GPa] | peak [MPa] | at [%] | "
            "first peak [MPa] | at [%] | re-hardening / softened at | breaks T/S | "
            "shares at peak: elastic / damping / friction / broken / kinetic | balance err | wall [s] |")
    out = [head, "|" + "---|" * (head.count("|") - 1)]
    for name in names:
        if name not in rows:
            continue
        d = rows[name]
        sh = d["energy_shares_at_peak"]
        shares_txt = (f"{sh['elastic']:.2f} / {sh['damping']:.2f} / {sh['friction']:.3f} / "
                      f"{sh['broken']:.3f} / {sh['kinetic']:.3f}")
        if d["energy_balance_error"] > 0.02:
            shares_txt = "not meaningful (energy created, see below)"
        depth = f"{d['depth_2d'] * 1e3:g} mm" if "3d" not in name else "-"
        out.append(
            f"| {name} | {d['plates']} | {d['n_particles']} | {d['coordination_initial']:.2f} | "
            f"{depth} | {d['strain_rate']:g} | {d['young_modulus'] / 1e9:.1f} | "
            f"{d['peak_stress'] / 1e6:.2f} | {abs(d['strain_at_peak']) * 100:.4f} | "
            f"{d['first_peak_stress'] / 1e6:.2f} | {abs(d['strain_at_first_peak']) * 100:.4f} | "
            f"{_shape(d)} | {d['n_broken_tension']}/{d['n_broken_shear']} | "
            f"{shares_txt} | {d['energy_balance_error']:.1e} | {d['wall_time_s']:.0f} |")
    return "\n".join(out)


def ratio_table(rows):
    """f_c / f_t and the convention-free E x depth per plate model and convention."""
    out = ["| plates | convention | f_c [MPa] | f_t [MPa] | f_c / f_t | E_c-test x depth [N/m] | E_t-test x depth [N/m] |",
           "|---|---|---|---|---|---|---|"]
    for plates in PLATES[:2]:
        for case, label in (("2d", "2D area"), ("2dL", "2D layer (paper's counts)"), ("3d", "3D cube")):
            c = rows.get(f"compression_{case}_{plates}_r1e-1")
            t = rows.get(f"tension_{case}_{plates}_r1e-{'1' if case == '3d' else '2'}")
            if not (c and t):
                continue
            depth = 1.0 if case == "3d" else c["depth_2d"]
            e_c = f"{c['young_modulus'] * depth:.3g}" if case != "3d" else f"{c['young_modulus'] / 1e9:.1f} GPa"
            e_t = f"{t['young_modulus'] * depth:.3g}" if case != "3d" else f"{t['young_modulus'] / 1e9:.1f} GPa"
            out.append(f"| {plates} | {label} | {c['peak_stress'] / 1e6:.2f} | {t['peak_stress'] / 1e6:.2f} | "
                       f"{c['peak_stress'] / t['peak_stress']:.1f} | {e_c} | {e_t} |")
    return "\n".join(out)


def lambda_table(rows):
    out = ["| lambda | case | grains | bonds/grain z (specimen) | E [GPa] | E over t = d_min [GPa] | peak [MPa] | at [%] | "
           "re-hardening / softened at | wall [s] | run |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for case in ("compression_2dL", "tension_2dL", "compression_3d", "tension_3d"):
        for lam in LAMBDAS[case.split("_")[1]]:
            d = rows.get(f"lambda{lam:.1f}_{case}")
            if d is None:
                continue
            thin = f"{d['young_modulus'] * d['depth_2d'] / 1e-3 / 1e9:.1f}" if "2d" in case else "-"
            # a run cut short (a machine restart): its peak counts only if the stress fell after it
            rising = abs(d["strain_at_peak"]) >= abs(d["final_strain"])
            peak = "-" if rising else f"{d['peak_stress'] / 1e6:.2f}"
            at = "-" if rising else f"{abs(d['strain_at_peak']) * 100:.4f}"
            run = "complete" if d.get("complete") else f"cut at {abs(d['final_strain']) * 100:.3f} %"
            out.append(f"| {lam:.1f} | {case} | {d['n_particles']} | {d['bond_coordination_specimen']:.2f} | "
                       f"{d['young_modulus'] / 1e9:.1f} | {thin} | {peak} | {at} | {_shape(d)} | "
                       f"{d['wall_time_s']:.0f} | {run} |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", action="store_true", help="run the cases whose results are missing")
    ap.add_argument("--jobs", type=int, default=1, help="runs at a time (one core each)")
    ap.add_argument("--markdown", action="store_true", help="print the tables of docs/validation.md")
    ap.add_argument("--only", nargs="*", help="restrict to these cases (names or prefixes)")
    a = ap.parse_args()
    names = [n for n in ALL if not a.only or any(n.startswith(p) for p in a.only)]
    if a.run:
        tasks.run([task(n) for n in names], a.jobs, record=True)
    rows = collect(list(ALL))
    sp, conv = spreads(rows), conventions(rows)
    seeded(conv, sp)
    (HERE / "validation.json").write_text(compact_json.dumps(
        {"paper": PAPER, "runs": rows, "spreads": sp, "conventions": conv}))
    figures(rows)
    if a.markdown:
        print(markdown(rows, list(RUNS)), "", ratio_table(rows), "", lambda_table(rows), sep="\n")
    for name, d in rows.items():
        print(f"{name:34s} E {d['young_modulus'] / 1e9:6.2f} GPa  peak {d['peak_stress'] / 1e6:6.2f} MPa "
              f"at {abs(d['strain_at_peak']) * 100:.4f} %  shape {_shape(d)}  breaks "
              f"{d['n_broken_tension']}/{d['n_broken_shear']}  {d['wall_time_s']:.0f} s"
              f"  {'complete' if d['complete'] else 'INCOMPLETE'}")


if __name__ == "__main__":
    main()
