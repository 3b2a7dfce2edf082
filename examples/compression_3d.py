"""3D compression of a concrete cube, one phase, until the stress has fallen to 0.3 x its peak.
--scale 1 is the paper's 0.1 m cube (about 125 000 spheres with d_min = 1 mm under lmpdem's
volume convention: see `lmpdem plan inputs/compression_3d.toml`); the default 0.3 gives a 30 mm
cube with a few thousand; --quick a 15 mm cube (a few hundred) at 1 /s, in seconds.

    .venv/bin/python examples/compression_3d.py [--scale 0.3] [--rate 0.1] [--quick]
"""
import argparse
from pathlib import Path

from lmpdem import GradingCurve, Numerics, Plates, RunOutput, SpecimenSpec, UniaxialLoading, UniaxialTest
from lmpdem import build_specimen, named_outline
from lmpdem.run.summary import format_summary

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--scale", type=float, default=0.3, help="size relative to the paper's 0.1 m cube")
ap.add_argument("--rate", type=float, default=0.1, help="strain rate [1/s]")
ap.add_argument("--quick", action="store_true", help="a 15 mm cube at 1 /s")
a = ap.parse_args()
scale, rate = (0.15, 1.0) if a.quick else (a.scale, a.rate)
d_max = max(min(12e-3, 0.1 * scale / 3), 2.5e-3)
spec = SpecimenSpec(outline=named_outline("compression", 3, scale),
                    grading=GradingCurve(1e-3, 2e-3, d_max), plates=Plates(thickness=0.5 * d_max))
specimen = build_specimen(spec)
final = 1.2e-2 if a.quick else 4e-3   # the small specimens soften later
print(specimen.stats)
test = UniaxialTest(specimen, UniaxialLoading("compression", strain_rate=rate, final_strain=final,
                                              stop_fraction=0.3), Numerics(damping=0.08), RunOutput())
summary = test.run(Path("out") / f"compression_3d_s{scale:g}.h5", overwrite=True)
print(format_summary(summary))
# what this example claims: a trustworthy 3D run past its peak
assert summary["complete"] and "untrustworthy" not in summary, summary
assert summary["stop_reason"] == "stress below 0.3 x peak", summary["status_line"]
