"""The paper's three-phase 2D compression (aggregate, cement matrix, ITZ; d_min = 0.5 mm)
until the stress has fallen to 0.3 x its peak; writes out/three_phase_compression_2d.h5,
prints the summary.  --quick: a 30 mm prism of grains 0.5-4 mm at 1 /s, in seconds.

    .venv/bin/python examples/three_phase_compression_2d.py [--rate 1e-2] [--quick]
"""
import argparse
from pathlib import Path

import numpy as np

from lmpdem import GradingCurve, Numerics, PhaseModel, Plates, RunOutput, SpecimenSpec, UniaxialLoading, UniaxialTest
from lmpdem import build_specimen, named_outline
from lmpdem.run.summary import format_summary

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--rate", type=float, default=1e-2, help="strain rate [1/s]")
ap.add_argument("--quick", action="store_true", help="a 30 mm prism of grains 0.5-4 mm at 1 /s")
a = ap.parse_args()
scale, d_max, plate, rate = (0.3, 4e-3, 2e-3, 1.0) if a.quick else (1.0, 12e-3, 6e-3, a.rate)
spec = SpecimenSpec(outline=named_outline("compression", 2, scale),
                    grading=GradingCurve(0.5e-3, 2e-3, d_max), phases=PhaseModel("three"),
                    plates=Plates(thickness=plate))
specimen = build_specimen(spec)
final = 1.2e-2 if a.quick else 4e-3   # the small specimens soften later
test = UniaxialTest(specimen, UniaxialLoading("compression", strain_rate=rate, final_strain=final,
                                              stop_fraction=0.3), Numerics(damping=0.08), RunOutput())
summary = test.run(Path("out") / "three_phase_compression_2d.h5", overwrite=True)
print(format_summary(summary))
# what this example claims: grains of the three phases in the specimen, a trustworthy run past its peak
sc = specimen.scene
grains = {sc.phases[p].name for p in np.unique(sc.phase[sc.role == 0])}
assert grains == {"aggregate", "aggregate_itz", "cement"}, grains
assert summary["complete"] and "untrustworthy" not in summary, summary["status_line"]
assert summary["stop_reason"] == "stress below 0.3 x peak", summary["status_line"]
