"""3D compression of a concrete cube, one phase.  scale = 1 is the paper's 0.1 m cube (about
125 000 spheres with d_min = 1 mm under lmpdem's volume convention: see `lmpdem plan
inputs/compression_3d.toml`); the default scale 0.3 gives a 30 mm cube with a few thousand.

    .venv/bin/python examples/compression_3d.py [scale] [strain_rate]
"""
import sys
from pathlib import Path

from lmpdem import Model
from lmpdem import GradingCurve, Plates, RunOutput, SpecimenSpec, UniaxialLoading, UniaxialTest, build_specimen, named_outline
from lmpdem.run.summary import format_summary

scale = float(sys.argv[1]) if len(sys.argv) > 1 else 0.3
rate = float(sys.argv[2]) if len(sys.argv) > 2 else 0.1
d_max = min(12e-3, 0.1 * scale / 3)
spec = SpecimenSpec(outline=named_outline("compression", 3, scale),
                    grading=GradingCurve(1e-3, 2e-3, max(d_max, 2.5e-3)), plates=Plates(thickness=0.5 * d_max))
specimen = build_specimen(spec)
print(specimen.stats)
test = UniaxialTest(specimen, UniaxialLoading("compression", strain_rate=rate, final_strain=4e-3,
                                              stop_fraction=0.3), Model(damping=0.08), RunOutput())
print(format_summary(test.run(Path("out") / f"compression_3d_s{scale:g}.h5")))
