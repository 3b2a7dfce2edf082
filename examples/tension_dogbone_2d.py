"""The paper's 2D dog-bone in uniaxial tension (D = 0.1 m, h = 0.15 m), Cundall damping 0.1.

    .venv/bin/python examples/tension_dogbone_2d.py [strain_rate] [scale]

scale 0.5 / 2 / 4 gives the geometrically similar specimens of h = 75 / 300 / 600 mm.
"""
import sys
from pathlib import Path

from lmpdem import Model
from lmpdem import GradingCurve, Plates, RunOutput, SpecimenSpec, UniaxialLoading, UniaxialTest, build_specimen, named_outline
from lmpdem.analysis.plots import plot_all
from lmpdem.run.summary import format_summary

rate = float(sys.argv[1]) if len(sys.argv) > 1 else 1e-2
scale = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
spec = SpecimenSpec(outline=named_outline("tension", 2, scale),
                    grading=GradingCurve(1e-3, 2e-3, 12e-3), plates=Plates(thickness=6e-3))
specimen = build_specimen(spec)
test = UniaxialTest(specimen, UniaxialLoading("tension", strain_rate=rate, final_strain=6e-4,
                                              stop_fraction=0.2),
                    Model(damping=0.1), RunOutput(snapshots=(5e-5, 1.5e-4, 5e-4)))
name = f"tension_2d_h{round(150 * scale)}"
summary = test.run(Path("out") / f"{name}.h5")
plot_all(Path("out") / f"{name}.h5", Path("out") / name)
print(format_summary(summary))
