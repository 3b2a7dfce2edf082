"""``lmpdem demo``: a small real simulation (the preset scene lmpdem/presets/demo_compression_2d.toml,
shipped inside the package) with plots and a summary: the packing, the compression test, the
results file, figures and the summary."""
from __future__ import annotations

import json
from pathlib import Path

DEMO_SCENE = Path(__file__).resolve().parent / "presets" / "demo_compression_2d.toml"
RESULTS_NAME = "demo.h5"   # in the output folder


def run_demo(output: Path, scene_file: Path = DEMO_SCENE, overwrite: bool = False) -> int:
    from .errors import Interrupted
    from .io import compose, scenefile
    from .analysis.plots import plot_all
    from .run.summary import format_summary

    output.mkdir(parents=True, exist_ok=True)
    spec = scenefile.load(scene_file)
    test = compose.uniaxial_test(spec)
    h5 = output / RESULTS_NAME
    try:
        summary = test.run(h5, overwrite=overwrite)
    except (KeyboardInterrupt, Interrupted) as exc:   # the file says so: name it
        raise Interrupted(str(exc) or "SIGINT", h5) from None
    figures = plot_all(h5, output)
    summary["figures"] = [str(f) for f in figures]
    (output / "summary.json").write_text(json.dumps(summary, indent=2))
    print(format_summary({k: v for k, v in summary.items() if k != "figures"}))
    print("figures:", *summary["figures"], sep="\n  ")
    return 0
