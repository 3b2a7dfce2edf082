"""Calibrate the paper's 2D concrete to a concrete's E, f_c and f_t, through the Python API.

The paper's specimens under the paper's conventions (stresses over the 3.2 mm layer, the
tension stress over the dog-bone's end width) fitted to E = 30 GPa, f_c = 43 MPa, f_t =
4.5 MPa at two packing seeds: out/calibrate_2d/calibrated.toml and calibration.md (about 15
minutes on two cores: docs/calibration.md).  --quick: the quick study's small specimens (a
couple of hundred grains, at 1 /s) to E = 9 GPa, f_c = 14.5 MPa, f_t = 4.05 MPa (the f_c/f_t these specimens give) at one seed
within 10 %, in about a minute.

    .venv/bin/python examples/calibrate_2d.py [--quick]
"""
import argparse
import logging

from lmpdem.calibration import calibrate
from lmpdem.studies.definitions import INPUTS, QUICK

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--quick", action="store_true", help="small specimens, one seed, within 10 %")
a = ap.parse_args()
logging.basicConfig(level=logging.INFO, format="%(message)s")
if a.quick:
    targets, seeds, tolerance = {"E": 9e9, "f_c": 14.5e6, "f_t": 4.05e6}, 1, 0.10
    sets = (*QUICK, "loading.strain_rate=1")
else:
    targets, seeds, tolerance = {"E": 30e9, "f_c": 43e6, "f_t": 4.5e6}, 2, 0.05
    sets = ("specimen.measure_2d=layer", "specimen.layer_depth=0.0032", "output.depth_2d=0.0032",
            "output.stress_area=end")
out, files = calibrate(INPUTS / "compression_2d.toml", targets, "out/calibrate_2d", seeds=seeds,
                       tolerance=tolerance, budget=12, sets=sets)
print("\n".join(map(str, files)))
for k, v in targets.items():
    print(f"{k}: {out.best.mean[k]:.4g} (target {v:.4g}, {out.best.mean[k] / v - 1:+.1%})")
print("calibrated:", {n: f"{v:.4g}" for n, v in out.best.params.items()})
assert out.met, out.unreachable or out.reason
