"""A run judges its own result: the checks that tell, from the run's own numbers, that a
complete run cannot be trusted (docs/reliability.md, "Runs that judge themselves").

Each check returns a reason naming the setting to change; the results file then carries
``untrustworthy`` (the reasons), the summary's status line says ``finished (untrustworthy:
...)``, ``lmpdem run --strict`` makes it an error and the CLI exits 3.
"""
from __future__ import annotations

import numpy as np

#: largest energy balance error |W - sum of energies| / W of a trustworthy run (measured: the
#: shipped scenes stay below 1e-3 at the default time step, docs/reliability.md)
BALANCE_LIMIT = 0.01
#: fewest output rows up to the stress peak (E and the peak are read from them)
MIN_ROWS_TO_PEAK = 20
#: largest share of all broken bonds that may break within one output interval
MAX_BREAK_SHARE = 0.5
#: breaks below which the share above says nothing
MIN_BREAKS = 20


def reasons(series: dict) -> list[str]:
    """The reasons, if any, why a complete run's series cannot be trusted."""
    out = []
    stress = np.abs(np.asarray(series.get("stress", []), float))
    n = len(stress)
    err = np.asarray(series.get("balance_error", []), float)
    err = err[np.isfinite(err)]
    if len(err) and err.max() > BALANCE_LIMIT:
        out.append(f"energy balance error {err.max():.3g} > {BALANCE_LIMIT:g}: lower "
                   "model.timestep_safety (or model.timestep)")
    if n < MIN_ROWS_TO_PEAK:
        out.append(f"only {n} output rows in the whole run (fewer than {MIN_ROWS_TO_PEAK}): lower "
                   "output.every")
        return out
    if stress.max() <= 0:
        out.append("no load on the specimen (peak stress 0): check the plates and the loading")
        return out
    ip = int(np.argmax(stress))
    if ip + 1 < MIN_ROWS_TO_PEAK:
        out.append(f"only {ip + 1} output rows up to the peak (fewer than {MIN_ROWS_TO_PEAK}): E and "
                   "the peak are not resolved; lower output.every (or loading.strain_rate)")
    broken = sum(np.asarray(series.get(k, np.zeros(n)), float) for k in ("n_broken_tension", "n_broken_shear"))
    total = float(broken[-1]) if n else 0.0
    if total >= MIN_BREAKS and n > 1:
        share = float(np.diff(np.concatenate([[0.0], broken])).max()) / total
        if share > MAX_BREAK_SHARE:
            out.append(f"{share:.0%} of the {int(total)} broken bonds broke within one output "
                       f"interval (more than {MAX_BREAK_SHARE:.0%}): failure is not resolved; lower "
                       "output.every or loading.strain_rate")
    return out


def judge(file) -> list[str]:
    """``reasons`` for the series a results file (``ResultsFile``, rank 0) holds (written)."""
    if file.f is None:
        return []
    keys = ("stress", "balance_error", "n_broken_tension", "n_broken_shear")
    return reasons({k: file.series[k][: file.n] for k in keys if k in file.series})
