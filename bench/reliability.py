"""Where the time step starts to cost accuracy, and what the hard cases do (docs/reliability.md).

    .venv/bin/python -m bench.reliability          # the time-step sweep on the demo specimen

Runs the demo scene (lmpdem/presets/demo_compression_2d.toml) at each timestep_safety (the time
step as a fraction of the stability limit 2/omega_max) to half its peak and prints the largest
energy balance error, the peak and E; writes bench/reliability.json."""
import tempfile
from pathlib import Path

from lmpdem.io import compose, scenefile

from . import compact_json

HERE = Path(__file__).resolve().parent

SAFETIES = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.98)
SCENE = HERE.parent / "lmpdem" / "presets" / "demo_compression_2d.toml"


def main():
    rows = []
    with tempfile.TemporaryDirectory() as wd:
        for s in SAFETIES:
            spec = scenefile.load(SCENE, ["output.progress=false", f"model.timestep_safety={s}"])
            d = compose.uniaxial_test(spec).run(Path(wd) / f"t{s}.h5")
            rows.append({"timestep_safety": s, "balance_error": d["energy_balance_error"],
                         "peak_MPa": d["peak_stress"] / 1e6, "E_GPa": d["young_modulus"] / 1e9,
                         "steps": d["steps"], "wall_s": d["wall_time_s"]})
            print(f"| {s} | {d['energy_balance_error']:.2e} | {d['peak_stress'] / 1e6:.2f} | "
                  f"{d['young_modulus'] / 1e9:.2f} | {d['steps']} |", flush=True)
    (HERE / "reliability.json").write_text(compact_json.dumps({"scene": str(SCENE.relative_to(HERE.parent)),
                                                              "timestep_sweep": rows}))


if __name__ == "__main__":
    main()
