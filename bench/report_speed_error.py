"""The speed-against-error sections of bench/report.md (``report``): the table of every run
against its converged reference, the adaptive-loading runs, and the Pareto figure."""
from __future__ import annotations

from pathlib import Path

from .run import ACCURACY, BALANCE, candidate, tolerance

CASES = {"c": "2D compression, area convention (1 353 grains)", "t": "2D tension, area convention (1 658 grains)",
         "cL": "2D compression, the paper's counts (3 996 grains)", "tL": "2D tension, the paper's counts (4 894 grains)"}
QUANTITIES = {"E": "E", "peak": "peak", "strain_at_peak": "strain at peak", "dissipated": "dissipated to 0.5 peak"}


def pct(x: float, tol: float | None = None) -> str:
    if x is None or x != x:
        return "-"
    s = f"{x * 100:+.1f}"
    return s + ("°" if tol is not None and abs(x) <= tol else "")


def knob(r: dict) -> str:
    kind = r.get("kind", "")
    if kind == "adaptive":
        return f"adaptive {r['fast']:g} -> {r['value']:g} /s" + (f", target {r['target']:g}" if "target" in r else "")
    if kind in ("reference", "scatter"):
        return f"{kind}, dt x {r.get('dt_factor', 1.0):g}"
    return f"{kind} = {r['value']:g}" if isinstance(r.get("value"), float) else f"{kind} = {r.get('value')}"


def speed_error_section(se: dict) -> list[str]:
    out = ["## Speed against error", "",
           "Errors relative to the case's reference (the mean of its reference runs: the slowest rate, at",
           "the default time step and at 0.99 x); ° marks an error within the tolerance: "
           f"{ACCURACY:.0%} or the measured",
           "scatter (next table) where larger.  E is the slope between 10 % and 40 % of the first peak;",
           "at fast rates the plate stress there is dominated by elastic waves, so E errors grow first.",
           "Wall times: whole runs, two at a time on the two cores (ratios between rows are what",
           "counts; the goals below are timed alone).", ""]
    for case, what in CASES.items():
        rows = {n: r for n, r in se["runs"].items() if r["case"] == case and "E" in r}
        if not rows:
            continue
        ref = se["references"].get(case)
        if not ref:
            out += [f"### {case}: {what}", "", "Its reference run is missing: "
                    + ", ".join(f"{n} ({r['wall_s']:.0f} s)" for n, r in rows.items()) + " have no errors.", ""]
            continue
        sc = se["scatter"].get(case, {})
        tol = {q: tolerance(sc, q) for q in QUANTITIES}
        out += [f"### {case}: {what}", "",
                f"Reference: E {ref['E'] / 1e9:.2f} GPa, peak {ref['peak'] / 1e6:.3f} MPa at "
                f"{ref['strain_at_peak'] * 100:.4f} %, dissipated {ref['dissipated']:.3g} J.  Scatter "
                "(spread of runs 1 % apart in time step, at the reference / at the base rate): "
                + ", ".join(f"{QUANTITIES[q]} {pct(sc.get('reference', {}).get(q))} / {pct(sc.get('base', {}).get(q))} %"
                            for q in QUANTITIES) + ".", "",
                "| run | knob | steps | wall [s] | E err [%] | peak err [%] | strain at peak err [%] | dissipated err [%] |",
                "|---|---|---|---|---|---|---|---|"]
        for n, r in sorted(rows.items(), key=lambda kv: kv[1]["wall_s"]):
            e = r.get("error", {})
            out.append(f"| {n} | {knob(r)} | {r['steps']} | {r['wall_s']:.1f} | "
                       + " | ".join(pct(e.get(q), tol[q]) for q in QUANTITIES) + " |")
        missing = [n for n, r in se["runs"].items() if r["case"] == case and "E" not in r]
        if missing:
            out += ["", "Not run (or not finished) for this report: " + ", ".join(missing) + "."]
        front = se.get("pareto", {}).get(case, [])
        best = candidate(se, case)
        out += ["", "Pareto front (no run is both faster and more accurate; error = the larger of |E| and "
                "|peak| error): " + " -> ".join(front) + ".",
                ("Recommended for this case: **" + best[0] + f"** ({knob(best[1])}, {best[1]['wall_s']:.1f} s): "
                 "the fastest run with E and peak within tolerance and an energy balance within "
                f"{BALANCE:g} of the work." if best else
                 "No run other than the references is within tolerance in both E and peak."), ""]
    return out


def adaptive_section(se: dict) -> list[str]:
    """Each adaptive run against the constant-rate runs of its case: the one nearest in wall time
    (equal wall: which is more accurate) and the fastest one at least as accurate (equal error)."""
    out = ["## Adaptive loading against constant rates", "",
           "Error = the larger of |E| and |peak| error.  Equal wall: the constant-rate run nearest in",
           "wall time; equal error: the fastest constant-rate run at least as accurate.  Errors below the",
           "case's tolerance (2 % or its scatter) cannot be told apart.", "",
           "| adaptive run | wall [s] | error [%] | tolerance [%] | equal wall: constant run, wall, error | "
           "equal error: constant run, wall |", "|---|---|---|---|---|---|"]
    err = lambda r: err_pct(r) / 100  # noqa: E731
    for n, r in se["runs"].items():
        if r.get("kind") != "adaptive" or "error" not in r:
            continue
        const = [(m, c) for m, c in se["runs"].items() if c["case"] == r["case"] and "error" in c
                 and c.get("kind") in ("rate", "reference")]
        if not const:
            continue
        m, c = min(const, key=lambda mc: abs(mc[1]["wall_s"] - r["wall_s"]))
        better = sorted((c2["wall_s"], m2) for m2, c2 in const if err(c2) <= err(r))
        eq = f"{better[0][1]}, {better[0][0]:.1f} s" if better else "none as accurate"
        tol = max(tolerance(se["scatter"].get(r["case"], {}), q) for q in ("E", "peak")) * 100
        out.append(f"| {n} | {r['wall_s']:.1f} | {err(r) * 100:.1f} | {tol:.1f} | {m}, {c['wall_s']:.1f} s, "
                   f"{err(c) * 100:.1f} % | {eq} |")
    return out + [""]


def err_pct(r: dict) -> float:
    """The larger of |E| and |peak| error [%], at least 0.01 (a log axis)."""
    return max(abs(r["error"]["E"]), abs(r["error"]["peak"]), 1e-4) * 100


def pareto_figure(se: dict, figs: Path) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cases = [c for c in CASES if c in se["references"]]
    fig, axes = plt.subplots(1, len(cases), figsize=(4.2 * len(cases), 3.6), squeeze=False)
    for ax, case in zip(axes[0], cases):
        rows = {n: r for n, r in se["runs"].items() if r["case"] == case and "error" in r}
        for kind, mk in (("rate", "o"), ("adaptive", "s"), ("reference", "*"), ("scatter", "x")):
            pts = [(r["wall_s"], err_pct(r)) for r in rows.values() if r.get("kind") == kind]
            if pts:
                ax.plot(*zip(*pts), mk, ls="none", label=kind)
        other = [(r["wall_s"], err_pct(r)) for r in rows.values()
                 if r.get("kind") not in ("rate", "adaptive", "reference", "scatter")]
        if other:
            ax.plot(*zip(*other), "^", ls="none", label="other knobs")
        front = [rows[n] for n in se.get("pareto", {}).get(case, []) if n in rows]
        if front:
            ax.plot([r["wall_s"] for r in front], [err_pct(r) for r in front], "k-", lw=0.8, label="Pareto front")
        ax.axhline(tolerance(se["scatter"].get(case, {}), "peak") * 100, color="grey", ls=":", label="tolerance")
        ax.set_xscale("log")
        ax.set_yscale("log")    # (errors below 0.01 % drawn at 0.01 %: the references)
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel("max(|E err|, |peak err|) [%]")
        ax.set_title(case, fontsize=9)
        ax.legend(fontsize=6)
    fig.tight_layout()
    figs.mkdir(parents=True, exist_ok=True)
    fig.savefig(figs / "pareto.png", dpi=100)
    plt.close(fig)
    return figs / "pareto.png"
