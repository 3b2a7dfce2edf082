"""The subcommands that hand scenes, packings and results to other programs (docs/interop.md,
docs/deck.md): ``export``, ``export-packing``, ``export-vtk``, ``export-yade``."""
from __future__ import annotations

from pathlib import Path


def _export(args) -> int:
    from .io import compose, scenefile
    from .io.export import export_deck
    from .io.outputs import check_folder_target

    spec = scenefile.load(args.scene, args.set)
    check_folder_target(args.output, spec.inputs())   # before packing
    d = compose.deck(spec)
    path, note = export_deck(d, args.output, spec.inputs())
    from .engine.runtime import lmp_executable

    print(f"wrote {path} ({len(d.commands)} commands, {d.meta.n_particles} particles, "
          f"{d.meta.n_bonds} bonds); run it in {path.parent} with lmpdem's own lmp (the LAMMPS "
          f"build its plugin was compiled against): {lmp_executable()} -in {path.name}")
    if note:
        print(note)
    return 0


def _export_packing(args) -> int:
    from .errors import ParameterError
    from .io import scenefile
    from .io.outputs import check_file_target
    from .io.packing_files import export_packing
    from .specimen.builder import build_specimen

    spec = scenefile.load(args.scene, args.set)
    if not spec.is_specimen:
        raise ParameterError(f"[{spec.test_scene}] is a test scene: export-packing needs a specimen")
    check_file_target(args.output, spec.inputs())   # before packing
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    specimen = build_specimen(spec.specimen_spec())
    path = export_packing(specimen, args.output, args.format)
    print(f"wrote {path} ({specimen.scene.n_particles} spheres)")
    return 0


def _export_vtk(args) -> int:
    from .io.outputs import check_folder_target
    from .io.vtk import export_vtk

    check_folder_target(args.output, [args.results])
    written = export_vtk(args.results, args.output)
    print(f"wrote {len(written) - 2} snapshots to {args.output}: {written[-2]} (ParaView), "
          f"{written[-1]} (OVITO, MDAnalysis)")
    return 0


def _export_yade(args) -> int:
    from .io import scenefile
    from .io.yade_script import export_yade

    spec = scenefile.load(args.scene, args.set)
    script, notes = export_yade(spec, args.output)
    print(f"wrote {script}; run it with: yade -n -x -j1 {script.name}  (in {script.parent}; -j1: one thread, as lmpdem)")
    for note in notes:
        print(f"note: {note}")
    return 0


def add_export_parsers(sub) -> None:
    """The export subcommands' parsers (on ``sub``, the CLI's subparsers)."""
    e = sub.add_parser("export", help="write an input deck that `lmp -in` runs")
    e.add_argument("scene", help="scene file (TOML)")
    e.add_argument("-o", "--output", required=True, help="output folder")
    e.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE", help="override a field")
    e.set_defaults(fn=_export)

    ep = sub.add_parser("export-packing", help="write the specimen's spheres (text x y z r, or a "
                        "LAMMPS data file with its bonds)")
    ep.add_argument("scene", help="scene file (TOML)")
    ep.add_argument("-o", "--output", required=True, help="packing file (.txt/.csv: text, "
                    ".data/.lmp: LAMMPS, unless --format)")
    ep.add_argument("--format", choices=["text", "lammps"], help="default: from the suffix")
    ep.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE", help="override a field")
    ep.set_defaults(fn=_export_packing)

    ev = sub.add_parser("export-vtk", help="snapshots of a results file as VTK files + .pvd "
                        "(ParaView) and a LAMMPS dump (OVITO)")
    ev.add_argument("results", help="results file (HDF5)")
    ev.add_argument("-o", "--output", required=True, help="output folder")
    ev.set_defaults(fn=_export_vtk)

    ey = sub.add_parser("export-yade", help="write the equivalent YADE script of a scene")
    ey.add_argument("scene", help="scene file (TOML)")
    ey.add_argument("-o", "--output", required=True, help="script file (its packing is written "
                    "beside it)")
    ey.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE", help="override a field")
    ey.set_defaults(fn=_export_yade)
