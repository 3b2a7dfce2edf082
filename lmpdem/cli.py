"""Command line: ``lmpdem verify | export | demo | schema`` (a thin layer over the Python API)."""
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
    from . import deck as deckmod
    from . import scenefile
    from .export import export_deck

    spec = scenefile.load(args.scene, args.set)
    scene, model, stages, outputs = spec.build()
    d = deckmod.build(scene, model, stages, outputs)
    path = export_deck(d, args.output, scene, model)
    print(f"wrote {path} ({len(d.commands)} commands, {scene.n_particles} particles, "
          f"{scene.n_bonds} bonds); run it with: lmp -in {path.name}  (in {path.parent})")
    if model.bond_law == "bpm-python" and scene.n_bonds:
        print("bpm-python: the exact criterion runs in Python: python run_exact.py; "
              "pure lmp breaks no bond (-var lmpdem_bpm_builtin 1: BPM's own sum criterion)")
    return 0


def _demo(args) -> int:
    from .demo import run_demo

    return run_demo(Path(args.output))


def _schema(args) -> int:
    from .scenefile import schema_markdown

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
