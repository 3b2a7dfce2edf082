"""The paper's 2D one-phase compression prism, through the Python API.

Packs the specimen (cached), compresses it at the given strain rate (default 1e-2 1/s, about
21 minutes on one core; the paper's 1e-3 1/s takes about 3.5 h: docs/validation.md) until the
stress has fallen to 0.3 x its peak, writes out/compression_2d.h5 and its figures, prints the
summary.  --quick: a 30 mm prism of grains 1-4 mm (about 200) at 1 /s, in seconds.

    .venv/bin/python examples/compression_2d.py [--rate 1e-2] [--quick]
"""
import argparse
from pathlib import Path

from lmpdem import GradingCurve, Numerics, Plates, Recipe, RunOutput, SpecimenSpec, UniaxialLoading, UniaxialTest
from lmpdem import build_specimen, named_outline
from lmpdem.analysis.plots import plot_all
from lmpdem.run.summary import format_summary

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--rate", type=float, default=1e-2, help="strain rate [1/s]")
ap.add_argument("--quick", action="store_true", help="a 30 mm prism of grains 1-4 mm at 1 /s")
a = ap.parse_args()
scale, d_max, plate, rate = (0.3, 4e-3, 2e-3, 1.0) if a.quick else (1.0, 12e-3, 6e-3, a.rate)
spec = SpecimenSpec(outline=named_outline("compression", 2, scale),
                    grading=GradingCurve(d_min=1e-3, d50=2e-3, d_max=d_max),
                    recipe=Recipe(volume_ratio=0.90), plates=Plates(thickness=plate))
specimen = build_specimen(spec)
print(specimen.stats)
test = UniaxialTest(specimen, UniaxialLoading("compression", strain_rate=rate, final_strain=4e-3,
                                              stop_fraction=0.3),
                    Numerics(damping=0.08), RunOutput(snapshots=(5e-4, 1.5e-3, 2.5e-3)))
out = Path("out")
summary = test.run(out / "compression_2d.h5", overwrite=True)
figures = plot_all(out / "compression_2d.h5", out / "compression_2d")
print(format_summary(summary))
# what this example claims: a trustworthy run past its peak, to the stop rule, and its figures
assert summary["complete"] and "untrustworthy" not in summary, summary["status_line"]
assert summary["stop_reason"] == "stress below 0.3 x peak", summary["status_line"]
assert summary["peak_stress"] > 0 and all(f.is_file() for f in figures), figures
