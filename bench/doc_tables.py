"""The tables of the documents (bench/docs.py fills them), each a function of committed results
files only: no number is computed here that its file does not hold (bench/doc_numbers.py checks
the prose the same way)."""
from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _load(rel: str) -> dict:
    return json.loads((ROOT / rel).read_text())


def _validation() -> dict:
    return _load("bench/validation.json")


def _pct(x: float, digits: int = 3) -> str:
    return f"{x * 100:.{digits}f}"


def validation_provenance() -> str:
    """Which commit, day and CPU made the runs of bench/validation.json."""
    groups: dict = {}
    for name, d in _validation()["runs"].items():
        p = d.get("provenance") or {}
        key = (p.get("commit", "not recorded")[:12], p.get("date", "")[:10], p.get("cpu", "not recorded"))
        groups.setdefault(key, []).append(name)
    out = ["| commit | date | CPU | runs |", "|---|---|---|---|"]
    for (commit, date, cpu), names in sorted(groups.items()):
        out.append(f"| {commit} | {date} | {cpu} | {len(names)} |")
    return "\n".join(out)


def validation_runs() -> str:
    from . import validation

    rows = {k: v for k, v in _nan(_validation()["runs"]).items() if v.get("complete")}
    return validation.markdown(rows, [n for n in validation.RUNS if "_seed" not in n])


def validation_ratios() -> str:
    from . import validation

    return validation.ratio_table(_nan(_validation()["runs"]))


def validation_lambda() -> str:
    from . import validation

    return validation.lambda_table(_nan(_validation()["runs"]))


def validation_spreads() -> str:
    out = ["| run | seeds | E [GPa] mean ± sd (spread) | peak [MPa] mean ± sd (spread) | strain at peak [%] mean ± sd (spread) |",
           "|---|---|---|---|---|"]
    for base, d in _validation()["spreads"].items():
        cells = []
        for q, scale, digits in (("young_modulus", 1e-9, 2), ("peak_stress", 1e-6, 2), ("strain_at_peak", 100, 4)):
            v = d[q]
            vals = " / ".join(f"{x * scale:.{digits}f}" for x in v["values"])
            cells.append(f"{vals}: {v['mean'] * scale:.{digits}f} ± {v['std'] * scale:.{digits}f} ({v['spread'] * 100:.1f} %)")
        out.append(f"| {base} | {d['seeds']} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def _paper(key: str) -> dict:
    return _load("bench/results/paper.json")["statements"][key]


def validation_conventions() -> str:
    """The paper's conventions table: each quantity under the convention the paper's text
    supports, beside the paper's value and the key of the sentence it rests on."""
    conv = _validation()["conventions"]
    c = conv.get("2dL")
    if c is None:
        return "(the paper-count runs are missing from bench/validation.json)"
    p = {k: _paper(k)["value"] for k in ("E_2d", "f_c_2d", "f_t_2d", "strain_peak_c", "strain_peak_t_fig13",
                                          "strain_peak_t_energy", "energy_ratio_c_t", "share_c_peak_elastic",
                                          "share_c_peak_plastic", "share_c_peak_damping", "share_t_peak_elastic",
                                          "share_t_peak_damping")}
    sy, st = c["shares_c_yade"] or {}, c["shares_t_yade"] or {}
    rows = [
        ("E [GPa], stress over the 3.2 mm layer (our default for these counts)", f"{p['E_2d']}", f"{c['E'] / 1e9:.2f}", "E_2d; depth: a choice, not the paper's"),
        ("E [GPa] over a d50 = 2 mm depth ('the specimen depth was always equal to the sphere diameter')", f"{p['E_2d']}", f"{c['E_over_d50'] / 1e9:.2f}", "E_2d"),
        ("E [GPa] over a 1 mm depth (the depth that fits E ≅ 2 E_c: a fit, not a convention)", f"{p['E_2d']}", f"{c['E_over_1mm'] / 1e9:.2f}", "E_over_Ec"),
        ("f_c [MPa] (3.2 mm layer)", f"{p['f_c_2d']}", f"{c['f_c'] / 1e6:.2f}", "f_c_2d"),
        ("f_t [MPa] over the neck (0.06 m)", f"{p['f_t_2d']}", f"{c['f_t_neck'] / 1e6:.2f}", "f_t_2d"),
        ("f_t [MPa] over the end width D = 0.1 m ('vertical normal stress along the top edge')", f"{p['f_t_2d']}", f"{c['f_t_end'] / 1e6:.2f}", "stress_top_edge"),
        ("f_c / f_t, tension over the neck", f"{_paper('f_c_over_f_t_from_values')['value']:.1f}", f"{c['f_c_over_f_t_neck']:.2f}", "f_c_2d, f_t_2d"),
        ("f_c / f_t, tension over the end width", f"{_paper('f_c_over_f_t_from_values')['value']:.1f}", f"{c['f_c_over_f_t_end']:.2f}", "f_c_2d, f_t_2d, stress_top_edge"),
        ("f_c / f_t of the means over three packing seeds: over the neck / over the end width", f"{_paper('f_c_over_f_t_from_values')['value']:.1f}",
         f"{c.get('f_c_over_f_t_neck_seed_mean', float('nan')):.2f} / {c.get('f_c_over_f_t_end_seed_mean', float('nan')):.2f}", "f_c_2d, f_t_2d"),
        ("plates' work up to the compressive peak over that up to the tensile peak (no area changes it)", f"almost {p['energy_ratio_c_t']}", f"{c['work_ratio_at_peaks']:.1f}", "energy_ratio_c_t"),
        ("strain at the compressive peak [%]", f"{p['strain_peak_c']}", _pct(c["strain_at_peak_c"]), "strain_peak_c"),
        ("strain at the tensile peak [%]", f"{p['strain_peak_t_fig13']} (Fig. 13) / {p['strain_peak_t_energy']} (energies)", _pct(c["strain_at_peak_t"], 4), "strain_peak_t_fig13, strain_peak_t_energy"),
        ("compression at the peak, shares of E = E_e + E_k + D_p + D_n as YADE books them: elastic / plastic / damping [%]",
         f"{p['share_c_peak_elastic']} / {p['share_c_peak_plastic']} / {p['share_c_peak_damping']}",
         f"{sy.get('elastic', float('nan')) * 100:.1f} / {sy.get('plastic', float('nan')) * 100:.1f} / {sy.get('damping', float('nan')) * 100:.1f}", "energy_books, share_c_peak_*"),
        ("compression at the peak, our books (shares of W: elastic / friction / damping / broken) [%]",
         f"{p['share_c_peak_elastic']} / {p['share_c_peak_plastic']} / {p['share_c_peak_damping']} / -",
         " / ".join(f"{c['shares_c'][k] * 100:.1f}" for k in ("elastic", "friction", "damping", "broken")), "share_c_peak_*"),
        ("tension at the peak, YADE's books: elastic / damping [%]", f"{p['share_t_peak_elastic']} / {p['share_t_peak_damping']}",
         f"{st.get('elastic', float('nan')) * 100:.1f} / {st.get('damping', float('nan')) * 100:.1f}", "share_t_peak_elastic, share_t_peak_damping"),
    ]
    out = ["| quantity, convention | paper | lmpdem (paper's counts, grain plates) | paper's statement (bench/results/paper.json) |",
           "|---|---|---|---|"]
    out += [f"| {q} | {pv} | {ov} | {k} |" for q, pv, ov, k in rows]
    return "\n".join(out)


def paper_sentences() -> str:
    """The sentences the conventions table rests on."""
    keys = ("E_2d", "E_over_Ec", "stress_top_edge", "energy_ratio_c_t", "strain_peak_c", "strain_peak_t_fig13",
            "strain_peak_t_energy", "energy_books", "share_c_peak_damping", "share_t_peak_damping")
    out = []
    for k in keys:
        s = _paper(k)
        text = " ".join(s["sentence"].split())
        out.append(f"* **{k}** ({s['where']}): \"{text}\"")
    return "\n".join(out)


STUDIES = ("density", "contact-modulus", "strain-rate", "damping", "min-size", "size-effect", "dimension",
           "phases", "energies")


def study(name: str, quick: bool) -> str:
    """A study's table and its measured trends (lmpdem.studies.report), from its committed
    results file (bench/results/studies[_quick]/NAME[-quick].json)."""
    from lmpdem.studies.report import table

    rel = f"bench/results/studies_quick/{name}-quick.json" if quick else f"bench/results/studies/{name}.json"
    if not (ROOT / rel).exists():
        return f"(not run: {rel} is missing)"
    d = _load(rel)
    return "\n".join([table(None, _nan(d["points"])), "", *[f"* {line}" for line in d["findings"]]])


def _nan(obj):
    """JSON's nulls back to the NaNs they were written for (lmpdem.studies writes NaN as null)."""
    if obj is None:
        return float("nan")
    if isinstance(obj, dict):
        return {k: _nan(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_nan(v) for v in obj]
    return obj


TABLES = {"validation.provenance": validation_provenance, "validation.runs": validation_runs,
          "validation.ratios": validation_ratios, "validation.lambda": validation_lambda,
          "validation.spreads": validation_spreads, "validation.conventions": validation_conventions,
          "paper.sentences": paper_sentences,
          **{f"study.{n}": (lambda n=n: study(n, False)) for n in STUDIES},
          **{f"study_quick.{n}": (lambda n=n: study(n, True)) for n in STUDIES}}


def _micro() -> dict:
    return _load("bench/results/micro.json")


def micro_runs() -> str:
    out = ["| run | grains | bonds | rate [1/s] | peak [MPa] at [%] | first peak [MPa] at [%] | snapshots | run wall [s] |",
           "|---|---|---|---|---|---|---|---|"]
    for name, d in _micro().items():
        s = d["summary"]
        out.append(f"| {name} | {s['n_particles']} | {s['n_bonds']} | {s['strain_rate']:g} | "
                   f"{s['peak_stress'] / 1e6:.2f} at {abs(s['strain_at_peak']) * 100:.4f} | "
                   f"{s['first_peak_stress'] / 1e6:.2f} at {abs(s['strain_at_first_peak']) * 100:.4f} | "
                   f"{d['derived']['snapshots']} | {s['wall_time_s']:.0f} |")
    return "\n".join(out)


def _fit(f: dict) -> str:
    if f is None or not f.get("width"):
        return "too few grains"
    w = f"{f['width'] * 1e3:.2f}"
    if not f.get("localized"):
        return f"({w}: no jump)"
    return w if f["width"] >= f["gap"] else f"{w} (below the {f['gap'] * 1e3:.2f} mm gap)"


def micro_localization() -> str:
    out = ["| run | strain [%] | section | width, 5 d50 strip [mm] | jump [µm] | width, 2 d50 strip [mm] | "
           "width, 5 d50 cells [mm] | damage zone [mm] | broken-contact spread [mm] |", "|---|---|---|---|---|---|---|---|---|"]
    for name, d in _micro().items():
        loc = d["analysis"]["localization"]
        for k, sec in enumerate(loc["sections"]):
            g = sec.get("grains") or {}
            dz = sec.get("damage_zone") or {}
            out.append(f"| {name if k == 0 else ''} | {loc['strain'] * 100:.3f} | {'αβγ'[k]} | {_fit(g)} | "
                       f"{g.get('jump', float('nan')) * 1e6:.0f} | {_fit(sec.get('grains_narrow'))} | "
                       f"{_fit(sec.get('cells'))} | {dz.get('width', float('nan')) * 1e3:.1f} | "
                       f"{dz.get('contact_spread', float('nan')) * 1e3:.1f} |")
    return "\n".join(out)


def micro_other() -> str:
    m = _micro()
    rows = []
    for name, d in m.items():
        a, dv = d["analysis"], d["derived"]
        c, r, f = a["cracks"], a["rotations"], a["forces"]
        strains = " / ".join(f"{x * 100:.3f}" for x in a["map_strains"])
        rows.append((name, "void ratio e (Fig. 7): start, least, last",
                     f"{dv['void_ratio_first']:.4f}, {dv['void_ratio_min']:.4f}, {dv['void_ratio_last']:.4f}"))
        rows.append((name, "interactions, lmpdem's series (intact + sliding bonds + contacts), start → last (Fig. 15)",
                     f"{c['interactions_first_last'][0]:.0f} → {c['interactions_first_last'][1]:.0f} "
                     f"({dv['interactions_change'] * 100:+.1f} %)"))
        rows.append((name, "interactions that exist (YADE's count: intact bonds + touching pairs), start → last",
                     f"{c['existing_interactions_first_last'][0]:.0f} → {c['existing_interactions_first_last'][1]:.0f} "
                     f"({dv['existing_interactions_change'] * 100:+.1f} %)"))
        rows.append((name, f"rotation of held grains, mean / 99th percentile [deg] at {strains} % (Figs. 17, 18)",
                     " ; ".join(f"{mu:.3f} / {p:.2f}" for mu, p in zip(r["held_mean_deg"], r["held_p99_deg"]))))
        rows.append((name, f"largest compressive / tensile force [N] at {strains} % (Fig. 20)",
                     " ; ".join(f"{e['max_compression_N']:.0f} / {e['max_tension_N']:.0f}" for e in f["extremes"])))
        v = dv["vortices"]
        rows.append((name, "vortices at the windowed snapshot nearest the peak (Fig. 19)",
                     "none" if not v else "; ".join(f"{x['diameter_mm']:.1f} mm, {x['rotation_deg']:.4f} deg" for x in v)))
    out = ["| run | quantity | lmpdem |", "|---|---|---|"]
    out += [f"| {n} | {q} | {v} |" for n, q, v in rows]
    return "\n".join(out)


def cracks_hypotheses() -> str:
    d = _load("bench/results/cracks.json")
    out = ["| run | grains | bonds | peak [MPa] at [%] | measured at [%] | breaks (share of bonds) | concentration | "
           "band index (at random) | band direction [deg] | tension breaks |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in d["runs"].items():
        out.append(f"| {r['label']} | {r['grains']} | {r['bonds']} | {r['peak_stress'] / 1e6:.2f} at "
                   f"{r['strain_at_peak'] * 100:.3f} | {r['strain_measured'] * 100:.3f} | {r['breaks']} "
                   f"({r['broken_share'] * 100:.1f} %) | {r['concentration']:.2f} | {r['band_index']:.2f} "
                   f"({r['band_index_random']:.2f} ± {r['band_index_random_sd']:.2f}) | {r['band_angle_deg']:.0f} | "
                   f"{r['tension_share'] * 100:.1f} % |")
    return "\n".join(out)


def validation_cpu() -> str:
    d = _load("bench/results/cpu_dependence.json")
    out = ["| code, NumPy kernels | grains | bonds | SHA-256 of positions and radii (first 16) |", "|---|---|---|---|"]
    out += [f"| {k} | {v['n_particles']} | {v['n_bonds']} | `{v['sha256'][:16]}` |" for k, v in d["packings"].items()]
    return "\n".join(out)


def validation_reproduce() -> str:
    """Each documented run rerun by its command on another CPU (bench/reproduce.py)."""
    d = _load("bench/results/reproduce.json")
    out = ["| run | made on | rerun on | bonds | numbers compared | the same bit for bit |", "|---|---|---|---|---|---|"]
    for cpu, m in d["machines"].items():
        out += [f"| {name} | {r['committed_on']} | {cpu} | {r['n_bonds']} | {r['numbers_compared']} | "
                f"{'yes' if r['identical'] else 'no: ' + ', '.join(r['differ'])} |" for name, r in m["runs"].items()]
    return "\n".join(out)


TABLES.update({"micro.runs": micro_runs, "micro.localization": micro_localization, "micro.other": micro_other,
               "cracks.hypotheses": cracks_hypotheses, "validation.cpu": validation_cpu,
               "validation.reproduce": validation_reproduce})


def studies_quick_summary() -> str:
    """One row per quick study: the paper's claim and the trends measured (its findings)."""
    out = ["| study | paper (figure) | quick: measured |", "|---|---|---|"]
    for name in STUDIES:
        rel = f"bench/results/studies_quick/{name}-quick.json"
        if not (ROOT / rel).exists():
            out.append(f"| {name} | | not run |")
            continue
        d = _load(rel)
        # the pre-peak bending only where the paper speaks of it (3D "more ductile")
        found = "; ".join(x for x in d["findings"] if "run wall time" not in x
                          and ("E eps_peak" not in x or name == "dimension"))
        out.append(f"| {name} | {d['paper']} ({d['figure']}) | {found} |")
    return "\n".join(out)


TABLES["studies_quick.summary"] = studies_quick_summary


def validation_sphere_counts() -> str:
    d = _load("bench/results/sphere_counts.json")
    out = ["| change (`lmpdem plan inputs/compression_3d.toml --json --set ...`) | spheres in the 10 cm cube | of the paper's |",
           "|---|---|---|"]
    out += [f"| {k} | {n} | {d['compression_of_paper'][k] * 100:.1f} % |" for k, n in d["compression"].items()]
    return "\n".join(out)


TABLES["validation.sphere_counts"] = validation_sphere_counts


LABELS = {"strain_at_compressive_peak": "strain at the compressive peak [%] (mean of three seeds)",
          "strain_at_tensile_peak_vs_fig13": "strain at the tensile peak [%] against Fig. 13",
          "strain_at_tensile_peak_vs_energy_section": "strain at the tensile peak [%] against the energy section",
          "f_c_over_f_t_end": "f_c / f_t, tension over the end width (means of three seeds)",
          "f_c_over_f_t_neck": "f_c / f_t, tension over the neck (means of three seeds)",
          "work_ratio_c_t": "plates' work to the compressive over the tensile peak",
          "damping_share_c_peak_yade_books": "damping share at the compressive peak [%], YADE's books",
          "elastic_share_c_peak_yade_books": "elastic share at the compressive peak [%], YADE's books",
          "E_over_E_c_layer_depth": "E / E_c, stress over the 3.2 mm layer",
          "size_effect_smallest_over_largest": "f_t of the smallest over the largest dog-bone run, less 1 (the paper: 75 over 600 mm)",
          "f_t_min_size_section3": "f_t [Pa] from d_min 1 to 0.5 mm, against section 3 (f_t grows with d_min)",
          "f_t_min_size_conclusions": "f_t [Pa] from d_min 1 to 0.5 mm, against the Conclusions (grows as d_min falls)",
          "energies_c_peak_elastic": "energies study (d_min 0.5 mm): elastic share at the compressive peak [%], our books",
          "energies_c_peak_plastic": "energies study: plastic (friction) share at the compressive peak [%]",
          "energies_c_peak_damping": "energies study: damping share at the compressive peak [%], our books",
          "energies_t_peak_elastic": "energies study: elastic share at the tensile peak [%]",
          "energies_work_ratio_c_t": "energies study: W at the compressive over W at the tensile peak",
          "f_c_rate_0.02_to_0.3": "f_c [Pa] from 0.02 to 0.3 /s (the paper's curves change from about 2e-2 /s up)"}


def verdicts() -> str:
    d = _load("bench/results/verdicts.json")
    out = ["| comparison | lmpdem | paper | difference | judged against | verdict |", "|---|---|---|---|---|---|"]
    for k, c in d["comparisons"].items():
        if "ours" in c:
            out.append(f"| {LABELS.get(k, k)} | {c['ours']:.4g} | {c['paper']:.4g} | {c['difference'] * 100:+.1f} % | "
                       f"± {c['allowed'] * 100:.1f} % | **{c['verdict']}** |")
        else:
            out.append(f"| {LABELS.get(k, k)} | {c['first']:.4g} → {c['last']:.4g} ({c['seeds']} seed"
                       f"{'s' if c['seeds'] > 1 else ''}) | {'up' if c['paper_direction'] > 0 else 'down' if c['paper_direction'] < 0 else 'no change'} | "
                       f"{c['change'] * 100:+.1f} % | spread {c['spread'] * 100:.1f} % | **{c['verdict']}** |")
    return "\n".join(out)


TABLES["verdicts"] = verdicts


def _calibration(name: str):
    def table() -> str:
        """A worked calibration (bench/calibration.py): its targets reached, then its path."""
        from lmpdem.calibration import report

        doc = _load(f"bench/results/calibration/{name}.json")
        return report.achieved_table(doc) + "\n\n" + report.path_table(doc)
    return table


TABLES.update({f"calibration.{n}": _calibration(n) for n in ("paper_2d", "paper_2d_ft27", "cube_3d")})
