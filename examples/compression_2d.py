"""The paper's 2D one-phase compression prism, through the Python API.

Packs the specimen (cached), compresses it at the strain rate given on the command line
(default 1e-2 1/s, 21 minutes; the paper's 1e-3 1/s takes about 3.5 h on one core:
docs/validation.md),
writes out/compression_2d.h5 and the figures, prints the summary.

    .venv/bin/python examples/compression_2d.py [strain_rate]
"""
import sys
from pathlib import Path

from lmpdem import Model
from lmpdem import GradingCurve, Plates, Recipe, RunOutput, SpecimenSpec, UniaxialLoading, UniaxialTest, build_specimen, named_outline
from lmpdem.analysis.plots import plot_all
from lmpdem.run.summary import format_summary

rate = float(sys.argv[1]) if len(sys.argv) > 1 else 1e-2
spec = SpecimenSpec(outline=named_outline("compression", 2),
                    grading=GradingCurve(d_min=1e-3, d50=2e-3, d_max=12e-3),
                    recipe=Recipe(volume_ratio=0.90), plates=Plates(thickness=6e-3))
specimen = build_specimen(spec)
print(specimen.stats)
test = UniaxialTest(specimen, UniaxialLoading("compression", strain_rate=rate, final_strain=4e-3,
                                              stop_fraction=0.3),
                    Model(damping=0.08), RunOutput(snapshots=(5e-4, 1.5e-3, 2.5e-3)))
out = Path("out")
summary = test.run(out / "compression_2d.h5")
plot_all(out / "compression_2d.h5", out / "compression_2d")
print(format_summary(summary))
