"""Command line: ``lmpdem run | summary | plot | analyze | plan | verify | export | demo | schema
| export-packing | export-vtk | export-yade | study | calibrate``
(a thin layer over the Python API)."""
from __future__ import annotations

import argparse
import errno
import json
import logging
import os
import sys
import warnings
from pathlib import Path

from ._version import __version__
from .engine.runtime import finalize_mpi, launch_rank, launch_size
from .errors import Interrupted, LmpdemError, ParameterError
from .cli_calibrate import add_calibrate_parser
from .cli_export import add_export_parsers
from .run.signals import handle_sigterm
from .logs import hide, show
from .run.summary import format_summary

EXIT_INTERNAL, EXIT_USER, EXIT_INCOMPLETE, EXIT_INTERRUPTED = 1, 2, 3, 130


log = logging.getLogger("lmpdem.cli")


def _say(line: str) -> None:
    """One line on stderr, from rank 0 only: errors (shown even with -q)."""
    if launch_rank() == 0:
        print(line, file=sys.stderr, flush=True)


def _strains(text: str | None) -> list[float] | None:
    if not text:
        return None
    try:
        return [float(x) for x in text.split(",")]
    except ValueError:
        raise ParameterError(f"--strains expects comma-separated numbers (e.g. 0.0015,0.002), got {text!r}") from None


def _verify(args) -> int:
    from . import verify

    names = args.case or None
    cases = verify.iter_cases(names, bond_law=args.bond_law, isolate=not args.in_process)
    if args.json:
        results = list(cases)
        print(verify.report(results, as_json=True))
    else:   # the table a row at a time, as each case finishes
        print(verify.HEADER, flush=True)
        results = []
        for r in cases:
            results.append(r)
            print(r.row(), flush=True)
        print(verify.verdict(results))
    return 0 if all(r.passed for r in results) else 1


def _run(args) -> int:
    from .engine.laws import check_ranks
    from .io import compose, scenefile
    from .io.outputs import check_output
    from .run.folder import RunFolder
    from .run.summary import json_safe

    # --json is for programs: no bar beside it
    sets = (args.set or []) + (["output.progress=false"] if args.json else [])
    if args.resume:
        out = check_output(args.scene, resume=True)
        spec = scenefile.from_results(out, sets)
    else:
        spec = scenefile.load(args.scene, sets)
        out = check_output(args.output or Path(args.scene).with_suffix(".h5").name,
                           inputs=spec.inputs(), overwrite=args.overwrite)
    check_ranks(spec.model(), launch_size())   # before anything runs
    _check_limits(spec, args.force)
    # the results file is locked from before the packing to the end of the run
    with RunFolder(out, rank=launch_rank()) as folder:
        test = compose.uniaxial_test(spec)
        for w in test.warnings(out):
            if args.strict:
                raise LmpdemError(f"{w} (--strict)")
            log.warning(w)
        log.info(f"{test.scene.n_particles} particles, {test.scene.n_bonds} bonds, dt = {test.model.timestep:.4g} "
                 f"s, {test.total_steps} steps -> {out}" + (" (resumed)" if args.resume else ""), extra={"tag": "run"})
        try:
            summary = test.run(out, resume=args.resume, folder=folder)
        except (KeyboardInterrupt, Interrupted) as exc:
            raise Interrupted(str(exc) or "SIGINT", out) from None
    if launch_rank() == 0:
        print(json.dumps(json_safe(summary), indent=2) if args.json else format_summary(summary))
    doubt = summary.get("untrustworthy")
    if doubt:
        what = f"{out}: the run finished but its result is untrustworthy: {doubt}"
        if args.strict:
            _say(f"lmpdem: error: {what} (--strict)")
        else:
            log.warning(what)
    return 0 if summary["complete"] and not doubt else EXIT_INCOMPLETE


def _check_limits(spec, force: bool) -> None:
    """Refuse (or with --force: warn about) a scene beyond the documented limits of ``lmpdem
    plan`` (steps, memory, wall time, particles, implausible materials), before anything is
    packed or allocated."""
    from .io.plan import limit_warnings, plan

    if not spec.is_specimen:
        return
    found = limit_warnings(plan(spec))
    if found and not force:
        raise LmpdemError(f"{found[0]}" + (f" (and {len(found) - 1} more: lmpdem plan)" if len(found) > 1
                                           else "") + "; --force runs it anyway")
    for w in found:
        log.warning(f"{w} (--force)")


def _summary(args) -> int:
    from .run.summary import json_safe, summary

    d = summary(args.results)
    print(json.dumps(json_safe(d), indent=2) if args.json else format_summary(d))
    return 0 if d["complete"] and "error" not in d and not d.get("untrustworthy") else EXIT_INCOMPLETE


def _plot(args) -> int:
    from .analysis.plots import plot_all
    from .io.outputs import check_folder_target

    strains = _strains(args.strains)
    check_folder_target(args.output, [args.results])
    for f in plot_all(args.results, args.output, strains):
        print(f)
    return 0


def _analyze(args) -> int:
    from .analysis.report import analyze
    from .io.outputs import check_folder_target

    check_folder_target(args.output, [args.results])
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

    from .io.plan import limit_warnings

    spec = scenefile.load(args.scene, args.set)
    d = plan(spec)
    d["warnings"] = limit_warnings(d)
    if args.json:
        print(json.dumps(d, indent=2))
    else:
        for k, v in d.items():
            if k != "warnings":
                print(f"{k:>40}: {v:.4g}" if isinstance(v, float) else f"{k:>40}: {v}")
        for w in d["warnings"]:
            log.warning(w)
    return 0


def _study(args) -> int:
    """``lmpdem study NAME`` (a study of the paper) or ``lmpdem study SCENE --vary KEY=V1,V2``."""
    from .studies import STUDIES, run_study
    from .studies.executors import executor_from_args

    values = []
    if args.vary and (args.quick or args.values):
        raise ParameterError("--quick and --values belong to the named studies, not to --vary")
    if args.values:
        try:
            values = [float(v) for v in args.values.split(",")]
        except ValueError:
            raise ParameterError(f"--values expects comma-separated numbers, got {args.values!r}") from None
    if args.seeds < 1 or (args.jobs is not None and args.jobs < 1):
        raise ParameterError("--seeds and --jobs must be at least 1")
    if not args.vary and args.name.endswith(".toml"):
        raise ParameterError(f"{args.name} is a scene file: give --vary section.key=v1,v2,... "
                             f"(named studies: {', '.join(STUDIES)})")
    try:
        states, files = run_study(args.name, args.output, quick=args.quick, seeds=args.seeds,
                                  jobs=args.jobs, sets=args.set or (), values=values, vary=args.vary,
                                  executor=executor_from_args(args))
    except (KeyboardInterrupt, Interrupted) as exc:
        raise Interrupted(str(exc) or "SIGINT", Path(args.output) / "points") from None
    for f in files:
        print(f)
    left = [t.path.name for t, st in states.items() if st != "complete"]
    if left:
        log.warning(f"{len(left)} runs incomplete (run the same command again to resume): "
                    + ", ".join(left[:5]) + (" ..." if len(left) > 5 else ""), extra={"tag": "study"})
    return EXIT_INCOMPLETE if left else 0


def _add_study_parser(sub) -> None:
    from .studies.executors import add_executor_arguments

    st = sub.add_parser("study", help="run one of the paper's parametric studies (or a sweep of "
                        "one key of a scene) in parallel processes, resumable; table and figure")
    st.add_argument("name", help="density, contact-modulus, strain-rate, damping, min-size, "
                    "size-effect, dimension, phases, energies, platen-friction, confinement; or a scene file "
                    "with --vary")
    st.add_argument("-o", "--output", required=True, help="output folder (results in "
                    "OUTPUT/points/, report OUTPUT/NAME.md/.json/.png)")
    st.add_argument("--quick", action="store_true", help="the scaled-down version (minutes)")
    st.add_argument("--seeds", type=int, default=1, help="packing seeds per point (default 1)")
    st.add_argument("--jobs", type=int, help="runs at a time (default: every core)")
    st.add_argument("--vary", metavar="SECTION.KEY=V1,V2,...", help="sweep this key of scene NAME")
    st.add_argument("--values", help="run only these values of the study's points (e.g. 75,150)")
    st.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE",
                    help="override a field of every point (after the study's own settings)")
    add_executor_arguments(st)
    st.set_defaults(fn=_study)


def _demo(args) -> int:
    from .demo import RESULTS_NAME, run_demo
    from .io.outputs import check_folder_target, check_output

    out = check_folder_target(args.output)
    check_output(out / RESULTS_NAME, overwrite=args.overwrite)   # refused as `lmpdem run` refuses it
    return run_demo(out, overwrite=args.overwrite)


def _schema(args) -> int:
    from .io.schema import schema_markdown

    print(schema_markdown(), end="")
    return 0


def _add_scene_parsers(sub) -> None:
    v = sub.add_parser("verify", help="run the two-sphere verification cases")
    v.add_argument("--case", action="append", help="case name (repeatable); default: all")
    v.add_argument("--json", action="store_true", help="print JSON instead of a table")
    v.add_argument("--bond-law", default="plugin", choices=["plugin", "bpm-python"],
                   help="law under test (default: plugin)")
    v.add_argument("--in-process", action="store_true", help="do not isolate cases in subprocesses")
    v.set_defaults(fn=_verify)

    r = sub.add_parser("run", help="run a scene (uniaxial test of a specimen) into an HDF5 file")
    r.add_argument("scene", help="scene file (TOML); with --resume the results file of the run")
    r.add_argument("-o", "--output", help="results file (default: SCENE name with .h5)")
    r.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE", help="override a field")
    r.add_argument("--json", action="store_true", help="print the summary as JSON")
    r.add_argument("--overwrite", action="store_true", help="replace an existing results file")
    r.add_argument("--resume", action="store_true", help="continue the run of results file SCENE "
                   "from its last checkpoint")
    r.add_argument("--strict", action="store_true", help="refuse to run on any warning, and make "
                   "an untrustworthy result an error")
    r.add_argument("--force", action="store_true", help="run a scene beyond the limits of "
                   "`lmpdem plan` (steps, memory, wall time, particles) anyway")
    r.set_defaults(fn=_run)

    pn = sub.add_parser("plan", help="estimate particles, bonds, time step, steps, memory, time")
    pn.add_argument("scene")
    pn.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE")
    pn.add_argument("--json", action="store_true")
    pn.set_defaults(fn=_plan)

    d = sub.add_parser("demo", help="run a small real simulation, write a plot, print a summary")
    d.add_argument("-o", "--output", default="out/demo", help="output folder")
    d.add_argument("--overwrite", action="store_true", help="replace the results of an earlier demo in that folder")
    d.set_defaults(fn=_demo)

    s = sub.add_parser("schema", help="print the scene-file reference (markdown)")
    s.set_defaults(fn=_schema)


def _add_results_parsers(sub) -> None:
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


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line, like every other error (exit 2)."""

    def error(self, message):
        _say(f"lmpdem: error: {message} (see {self.prog} --help)")
        sys.exit(EXIT_USER)


def _interrupted_line(exc) -> str:
    """What an interruption left: the results file's record, or nothing written."""
    from .run.reader import read

    what = str(exc.args[0]) if exc.args and exc.args[0] else "SIGINT"
    out = exc.args[1] if len(exc.args) > 1 else None
    if out is not None and Path(out).is_dir():   # a study: each run's file says so
        return f"lmpdem: interrupted ({what}); the runs under {out} say so: run the same command again to resume"
    try:
        recorded = out is not None and read(out).attrs.get("status") == "interrupted"
    except LmpdemError:
        recorded = False
    return f"lmpdem: interrupted ({what}); " + (f"{out} says so and keeps what was written" if recorded
                                                 else "no results file was written")


def main(argv=None) -> int:
    p = _Parser(prog="lmpdem", description=__doc__)
    p.add_argument("--debug", action="store_true", help="show the traceback of an internal error")
    p.add_argument("--version", action="version", version=f"lmpdem {__version__}")
    sub = p.add_subparsers(dest="cmd", required=True, parser_class=_Parser)
    _add_scene_parsers(sub)
    _add_results_parsers(sub)
    add_export_parsers(sub)
    _add_study_parser(sub)
    add_calibrate_parser(sub)
    # -q / -v before or after the command (a command's own default must not reset the main one's)
    for parser, default in ((p, 0), *((s, argparse.SUPPRESS) for s in sub.choices.values())):
        parser.add_argument("-q", "--quiet", action="count", default=default, help="only warnings and errors")
        parser.add_argument("-v", "--verbose", action="count", default=default, help="also debugging messages")
    args = p.parse_args(argv)
    debug = args.debug or bool(os.environ.get("LMPDEM_DEBUG"))
    shown = show(min(logging.ERROR, max(logging.DEBUG, logging.INFO + 10 * (args.quiet - args.verbose))), launch_rank())
    warnings.showwarning = lambda message, *a, **k: log.warning(str(message))
    # SIGTERM ends any command as Ctrl-C does: files closed, temporary folders removed, exit 130
    handle_sigterm()
    try:
        return args.fn(args)
    except LmpdemError as exc:
        _say(f"lmpdem: error: {exc}")
        return EXIT_USER
    except (KeyboardInterrupt, Interrupted) as exc:
        _say(_interrupted_line(exc))
        return EXIT_INTERRUPTED
    except MemoryError:
        _say("lmpdem: error: out of memory: the scene needs more than this machine has (lmpdem plan "
             "estimates it; make the specimen smaller, or raise grading.d_min)")
        return EXIT_USER
    except Exception as exc:
        if isinstance(exc, OSError) and exc.errno in (errno.ENOSPC, errno.EDQUOT):
            _say("lmpdem: error: no space left on the disk" + (f" for {exc.filename}" if exc.filename else "")
                 + ": free some space (or write elsewhere) and run the command again")
            return EXIT_USER
        if debug:
            raise
        # from whichever rank it happened on: the other ranks may not have it
        where = f" (rank {launch_rank()})" if launch_size() > 1 else ""
        print(f"lmpdem: internal error{where}: {type(exc).__name__}: {exc} (rerun with --debug, "
              "or LMPDEM_DEBUG=1, for the traceback; please report it)", file=sys.stderr, flush=True)
        return EXIT_INTERNAL
    finally:
        hide(shown)
        if launch_size() > 1:
            finalize_mpi()


if __name__ == "__main__":
    sys.exit(main())
