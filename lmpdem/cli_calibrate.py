"""``lmpdem calibrate``: the micro-parameters of a scene fitted to a concrete's measured
properties (docs/calibration.md)."""
from __future__ import annotations

import logging
from pathlib import Path

from .errors import Interrupted, ParameterError

log = logging.getLogger("lmpdem.calibration")
EXIT_USER, EXIT_INCOMPLETE = 2, 3


def _calibrate(args) -> int:
    from .calibration import TARGETS, calibrate, parse_free, parse_targets
    from .studies.executors import executor_from_args

    if args.jobs is not None and args.jobs < 1:
        raise ParameterError(f"--jobs must be at least 1, got {args.jobs}")
    targets = parse_targets(args.target)
    free = parse_free(args.free, targets)
    try:
        out, files = calibrate(args.scene, targets, args.output, free=free, seeds=args.seeds,
                               tolerance=args.tolerance, budget=args.budget, sets=args.set or (),
                               executor=executor_from_args(args))
    except (KeyboardInterrupt, Interrupted) as exc:
        raise Interrupted(str(exc) or "SIGINT", Path(args.output) / "points") from None
    for f in files:
        print(f)
    b = out.best
    for k, v in targets.items():
        t = TARGETS[k]
        print(f"{k:>5}: {t.shown(b.mean[k]):>12} (target {t.shown(v)}, {b.mean[k] / v - 1:+.1%}, "
              f"spread {b.spread[k]:.1%})")
    print("calibrated: " + ", ".join(f"{n} = {v:.5g}" for n, v in b.params.items()))
    if out.unreachable:
        log.error(out.unreachable)
        return EXIT_USER
    if not out.met:
        log.warning(f"not every target met: {out.reason} (raise --budget and run the same command "
                    "again: the runs made are reused)")
        return EXIT_INCOMPLETE
    return 0


def add_calibrate_parser(sub) -> None:
    from .studies.executors import add_executor_arguments

    c = sub.add_parser("calibrate", help="fit the micro-parameters (E_c, T, C, ...) of a scene to "
                       "a concrete's E, nu, f_c, f_t, f_sp, G_F; resumable")
    c.add_argument("scene", help="scene file of the concrete (its specimen is the compression "
                   "and tension test; a disc and a notched beam of it for f_sp and G_F)")
    c.add_argument("--target", action="append", metavar="NAME=VALUE", required=True,
                   help="a measured property, SI units: E, nu, f_c, f_t, f_sp, G_F (repeat)")
    c.add_argument("--free", metavar="P1,P2,...", help="parameters to change: E_c, T, C, nu_c, mu, "
                   "lambda (default: E_c if E is a target, T and C if a strength is)")
    c.add_argument("--seeds", type=int, default=1, help="packing seeds per evaluation (default 1)")
    c.add_argument("--tolerance", type=float, default=0.05, help="relative tolerance of every "
                   "target (default 0.05; the packing spread where that is larger)")
    c.add_argument("--budget", type=int, default=20, help="evaluations at most (default 20)")
    c.add_argument("--jobs", type=int, help="runs at a time with --executor local (default: every core)")
    c.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE",
                   help="override a field of every run")
    c.add_argument("-o", "--output", required=True, help="output folder (runs in OUTPUT/points/, "
                   "calibrated.toml, calibration.md/.json/.png)")
    add_executor_arguments(c)
    c.set_defaults(fn=_calibrate)
