"""Where a command writes: output paths checked before anything is packed or run, so nothing
is overwritten by surprise and a bad path fails at once with a clear message."""
from __future__ import annotations

import os
import shutil
from pathlib import Path

from ..errors import ParameterError


def check_output(path, inputs=(), overwrite: bool = False, resume: bool = False,
                 remove: bool = True) -> Path:
    """The results file ``path``, checked: not one of ``inputs``, not a folder, in a writable
    folder, and (unless ``overwrite`` or ``resume``) not already there.  With ``overwrite`` the
    old file and its run folder (``path`` with suffix .run) are removed, where ``remove`` (one
    rank of an MPI run: the others only check)."""
    out = Path(path)
    for src in inputs:
        if src is not None and Path(src).exists() and out.resolve() == Path(src).resolve():
            raise ParameterError(f"-o {out}: that is an input of this run ({src}); choose another output")
    if out.is_dir():
        raise ParameterError(f"-o {out}: is a folder; give a results file name (e.g. {out / 'run.h5'})")
    parent = out.parent if str(out.parent) else Path(".")
    for p in [parent, *parent.parents]:
        if p.exists():
            if not p.is_dir():
                raise ParameterError(f"-o {out}: {p} is a file, not a folder")
            if not os.access(p, os.W_OK | os.X_OK):
                raise ParameterError(f"-o {out}: cannot write in {p} (permission denied)")
            break
    if resume:
        if not out.is_file():
            raise ParameterError(f"--resume {out}: no such results file")
        return out
    if out.exists() and not overwrite:
        raise ParameterError(f"-o {out}: exists; pass --overwrite to replace it (and its run "
                             f"folder {out.with_suffix('.run')}) or choose another name")
    if overwrite and remove:
        out.unlink(missing_ok=True)
        shutil.rmtree(out.with_suffix(".run"), ignore_errors=True)
    return out
