"""The paper's three-phase 2D compression (aggregate, cement matrix, ITZ; d_min = 0.5 mm).

    .venv/bin/python examples/three_phase_compression_2d.py [strain_rate]
"""
import sys
from pathlib import Path

from lmpdem import Model
from lmpdem import GradingCurve, PhaseModel, Plates, RunOutput, SpecimenSpec, UniaxialLoading, UniaxialTest, build_specimen, named_outline
from lmpdem.run.summary import format_summary

rate = float(sys.argv[1]) if len(sys.argv) > 1 else 1e-2
spec = SpecimenSpec(outline=named_outline("compression", 2),
                    grading=GradingCurve(0.5e-3, 2e-3, 12e-3), phases=PhaseModel("three"),
                    plates=Plates(thickness=6e-3))
specimen = build_specimen(spec)
test = UniaxialTest(specimen, UniaxialLoading("compression", strain_rate=rate, final_strain=4e-3,
                                              stop_fraction=0.3), Model(damping=0.08), RunOutput())
print(format_summary(test.run(Path("out") / "three_phase_compression_2d.h5")))
