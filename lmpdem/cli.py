"""Command line: ``lmpdem run | summary | plot | analyze | plan | verify | export | demo | schema``
(a thin layer over the Python API)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .errors import LmpdemError


def _verify(args) -> int:
    from . import verify

    names = args.case or None
    results = verify.run_cases(names, bond_law=args.bond_law, isolate=not args.in_process)
    print(verify.report(results, as_json=args.json))
    return 0 if all(r.passed for r in results) else 1


def _export(args) -> int:
    from .io import scenefile
    from .io.export import export_deck

    spec = scenefile.load(args.scene, args.set)
    d = spec.deck()
    path, note = export_deck(d, args.output)
    print(f"wrote {path} ({len(d.commands)} commands, {d.meta.n_particles} particles, "
          f"{d.meta.n_bonds} bonds); "
          f"run it with: lmp -in {path.name}  (in {path.parent})")
    if note:
        print(note)
    return 0


def _run(args) -> int:
    import json

    from .io import scenefile
    from .run.summary import format_summary

    spec = scenefile.load(args.scene, args.set)
    test = spec.uniaxial_test()
    out = args.output or str(Path(args.scene).with_suffix(".h5").name)
    print(f"lmpdem run: {test.scene.n_particles} particles, {test.scene.n_bonds} bonds, "
          f"dt = {test.model.timestep:.4g} s, {test.total_steps} steps -> {out}", file=sys.stderr)
    summary = test.run(out)
    print(json.dumps(summary, indent=2) if args.json else format_summary(summary))
    return 0


def _summary(args) -> int:
    import json

    from .run.summary import format_summary, summary

    d = summary(args.results)
    print(json.dumps(d, indent=2) if args.json else format_summary(d))
    return 0


def _plot(args) -> int:
    from .analysis.plots import plot_all

    strains = [float(x) for x in args.strains.split(",")] if args.strains else None
    for f in plot_all(args.results, args.output, strains):
        print(f)
    return 0


def _analyze(args) -> int:
    from .analysis.report import analyze

    sections = [_section(text) for text in args.section or []]
    numbers, files = analyze(args.results, args.output, args.strain or None, sections or None,
                             args.profile_strain)
    for f in files:
        print(f)
    for note in numbers["notes"]:
        print(f"note: {note}", file=sys.stderr)
    return 0


def _section(text: str):
    from .errors import ParameterError

    try:
        x0, y0, x1, y1 = (float(v) for v in text.split(","))
    except ValueError:
        raise ParameterError(f"--section expects X0,Y0,X1,Y1 (m), got {text!r}") from None
    return (x0, y0), (x1, y1)


def _plan(args) -> int:
    import json

    from .io import scenefile
    from .io.plan import plan

    spec = scenefile.load(args.scene, args.set)
    d = plan(spec)
    if args.json:
        print(json.dumps(d, indent=2))
    else:
        for k, v in d.items():
            print(f"{k:>40}: {v:.4g}" if isinstance(v, float) else f"{k:>40}: {v}")
    return 0


def _demo(args) -> int:
    from .demo import run_demo

    return run_demo(Path(args.output))


def _schema(args) -> int:
    from .io.scenefile import schema_markdown

    print(schema_markdown(), end="")
    return 0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="lmpdem", description=__doc__)
    sub = p.add_subparsers(dest="cmd", required=True)

    v = sub.add_parser("verify", help="run the two-sphere verification cases")
    v.add_argument("--case", action="append", help="case name (repeatable); default: all")
    v.add_argument("--json", action="store_true", help="print JSON instead of a table")
    v.add_argument("--bond-law", default="plugin", choices=["plugin", "bpm-python"],
                   help="law under test (default: plugin)")
    v.add_argument("--in-process", action="store_true", help="do not isolate cases in subprocesses")
    v.set_defaults(fn=_verify)

    e = sub.add_parser("export", help="write an input deck that `lmp -in` runs")
    e.add_argument("scene", help="scene file (TOML)")
    e.add_argument("-o", "--output", required=True, help="output folder")
    e.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE", help="override a field")
    e.set_defaults(fn=_export)

    r = sub.add_parser("run", help="run a scene (uniaxial test of a specimen) into an HDF5 file")
    r.add_argument("scene", help="scene file (TOML)")
    r.add_argument("-o", "--output", help="results file (default: SCENE name with .h5)")
    r.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE", help="override a field")
    r.add_argument("--json", action="store_true", help="print the summary as JSON")
    r.set_defaults(fn=_run)

    sm = sub.add_parser("summary", help="summarise a results file")
    sm.add_argument("results")
    sm.add_argument("--json", action="store_true")
    sm.set_defaults(fn=_summary)

    pl = sub.add_parser("plot", help="PNG figures of a results file")
    pl.add_argument("results")
    pl.add_argument("-o", "--output", required=True, help="output folder")
    pl.add_argument("--strains", help="comma-separated strain magnitudes of the crack maps "
                    "(default: peak and end)")
    pl.set_defaults(fn=_plot)

    an = sub.add_parser("analyze", help="micro-level analysis (the paper's Figs. 13-23): PNGs and "
                        "analysis.json")
    an.add_argument("results")
    an.add_argument("-o", "--output", required=True, help="output folder")
    an.add_argument("--strain", type=float, nargs="+", help="strain magnitudes of the maps "
                    "(snapshots; default: a third of the peak strain, the peak, twice it)")
    an.add_argument("--profile-strain", type=float, help="strain of the displacement profiles "
                    "(default: the snapshot nearest 4/3 of the peak strain)")
    an.add_argument("--section", action="append", metavar="X0,Y0,X1,Y1",
                    help="a section for the profiles, in m in the specimen's plane (repeatable; "
                    "default: three across the main crack)")
    an.set_defaults(fn=_analyze)

    pn = sub.add_parser("plan", help="estimate particles, bonds, time step, steps, memory, time")
    pn.add_argument("scene")
    pn.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE")
    pn.add_argument("--json", action="store_true")
    pn.set_defaults(fn=_plan)

    d = sub.add_parser("demo", help="run a small real simulation, write a plot, print a summary")
    d.add_argument("-o", "--output", default="out/demo", help="output folder")
    d.set_defaults(fn=_demo)

    s = sub.add_parser("schema", help="print the scene-file reference (markdown)")
    s.set_defaults(fn=_schema)

    args = p.parse_args(argv)
    try:
        return args.fn(args)
    except LmpdemError as exc:
        print(f"lmpdem: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
