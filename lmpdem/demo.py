"""``lmpdem demo``: a small real simulation with a plot and a summary."""
from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from . import scenefile
from .simulation import Simulation

DEMO_SCENE = Path(__file__).resolve().parent.parent / "inputs" / "cluster_tension.toml"


def run_demo(output: Path, scene_file: Path = DEMO_SCENE) -> int:
    """Pull the bonded cluster of ``inputs/cluster_tension.toml`` apart; plot force vs displacement
    of the driven layer and print a summary (JSON also written to summary.json)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    output.mkdir(parents=True, exist_ok=True)
    spec = scenefile.load(scene_file)
    scene, model, stages, outputs = spec.build()
    top = scene.indices("top")
    rows = []

    def record(sim):
        a = sim.engine.snapshot("x", "f")
        z = a["x"][top, 2].mean()
        rows.append((sim.step, z, -a["f"][top, 2].sum()))

    t0 = time.perf_counter()
    with Simulation(scene, model, stages, workdir=output / "run", outputs=outputs) as sim:
        sim.observe(record, every=20)
        sim.run()
        events = list(sim.checker.events) if sim.checker else []
        steps = sim.step
    wall = time.perf_counter() - t0
    r = np.array(rows)
    disp = r[:, 1] - r[0, 1]
    force = r[:, 2]
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(disp * 1e6, force, "k-")
    ax.set_xlabel("top displacement [um]")
    ax.set_ylabel("force on top layer [N]")
    ax.set_title("bonded cluster in tension")
    fig.tight_layout()
    fig.savefig(output / "force_displacement.png", dpi=120)
    modes = [e[4] for e in events]
    summary = {
        "scene": str(scene_file), "n_particles": scene.n_particles, "n_bonds": scene.n_bonds,
        "peak_force_N": float(force.max()), "displacement_at_peak_m": float(disp[np.argmax(force)]),
        "n_bonds_broken": len(events), "n_broken_tension": modes.count("tension"),
        "n_broken_shear": modes.count("shear"), "steps": int(steps), "wall_time_s": round(wall, 2),
        "plot": str(output / "force_displacement.png"),
    }
    (output / "summary.json").write_text(json.dumps(summary, indent=2))
    for k, v in summary.items():
        print(f"{k:>24}: {v}")
    return 0
