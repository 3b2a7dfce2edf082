"""The paper's 2D dog-bone in uniaxial tension (D = 0.1 m, h = 0.15 m), Cundall damping 0.1,
until the stress has fallen to 0.2 x its peak; writes out/tension_2d_h150.h5 and its figures,
prints the summary.  --scale 0.5 / 2 / 4 gives the geometrically similar specimens of
h = 75 / 300 / 600 mm; --quick a 45 mm dog-bone of grains 1-4 mm at 0.3 /s, in seconds.

    .venv/bin/python examples/tension_dogbone_2d.py [--rate 1e-2] [--scale 1] [--quick]
"""
import argparse
from pathlib import Path

from lmpdem import GradingCurve, Numerics, Plates, RunOutput, SpecimenSpec, UniaxialLoading, UniaxialTest
from lmpdem import build_specimen, named_outline
from lmpdem.analysis.plots import plot_all
from lmpdem.run.summary import format_summary

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--rate", type=float, default=1e-2, help="strain rate [1/s]")
ap.add_argument("--scale", type=float, default=1.0, help="size relative to the paper's (h = 150 mm)")
ap.add_argument("--quick", action="store_true", help="a 45 mm dog-bone of grains 1-4 mm at 0.3 /s")
a = ap.parse_args()
scale, d_max, plate, rate = (0.3, 4e-3, 2e-3, 0.3) if a.quick else (a.scale, 12e-3, 6e-3, a.rate)
spec = SpecimenSpec(outline=named_outline("tension", 2, scale),
                    grading=GradingCurve(1e-3, 2e-3, d_max), plates=Plates(thickness=plate))
specimen = build_specimen(spec)
test = UniaxialTest(specimen, UniaxialLoading("tension", strain_rate=rate, final_strain=6e-4,
                                              stop_fraction=0.2),
                    Numerics(damping=0.1), RunOutput(snapshots=(5e-5, 1.5e-4, 5e-4)))
name = f"tension_2d_h{round(150 * scale)}"
summary = test.run(Path("out") / f"{name}.h5", overwrite=True)
figures = plot_all(Path("out") / f"{name}.h5", Path("out") / name)
print(format_summary(summary))
# what this example claims: a trustworthy run that breaks bonds in tension, and its figures
assert summary["complete"] and "untrustworthy" not in summary, summary["status_line"]
assert summary["peak_stress"] > 0 and summary["n_broken_tension"] > summary["n_broken_shear"], summary
assert all(f.is_file() for f in figures), figures
