"""Where a command writes: output paths checked before anything is packed or run, so nothing
is overwritten by surprise, no command writes over a file it reads, and a bad path fails at
once with one line (exit 2)."""
from __future__ import annotations

import os
from pathlib import Path

from ..errors import ParameterError

RUN_SUFFIX = ".run"   # a results file's run folder: OUT.h5 -> OUT.run


def _same(a: Path, b) -> bool:
    return b is not None and Path(b).exists() and a.resolve() == Path(b).resolve()


def _check_parent(flag: str, out: Path) -> None:
    parent = out.parent if str(out.parent) else Path(".")
    for p in [parent, *parent.parents]:
        if p.exists():
            if not p.is_dir():
                raise ParameterError(f"{flag} {out}: {p} is a file, not a folder")
            if not os.access(p, os.W_OK | os.X_OK):
                raise ParameterError(f"{flag} {out}: cannot write in {p} (permission denied)")
            return


def check_file_target(path, inputs=(), flag: str = "-o") -> Path:
    """A file a command will write: not one of ``inputs`` (the files it reads), not a folder,
    in a folder that exists or can be made and is writable."""
    out = Path(path)
    for src in inputs:
        if _same(out, src):
            raise ParameterError(f"{flag} {out}: that is an input of this command ({src}); "
                                 "choose another output")
    if out.is_dir():
        raise ParameterError(f"{flag} {out}: is a folder; give a file name (e.g. {out / 'out'})")
    _check_parent(flag, out)
    return out


def check_folder_target(path, inputs=(), flag: str = "-o") -> Path:
    """A folder a command will write into: not an input, not an existing file, in a writable
    place (each file the command writes inside it: ``check_file_target``)."""
    out = Path(path)
    for src in inputs:
        if _same(out, src):
            raise ParameterError(f"{flag} {out}: that is an input of this command ({src}); give "
                                 "an output folder")
    if out.exists() and not out.is_dir():
        raise ParameterError(f"{flag} {out}: is a file; give an output folder")
    _check_parent(flag, out / "x")
    return out


def check_output(path, inputs=(), overwrite: bool = False, resume: bool = False) -> Path:
    """The results file ``path`` of ``lmpdem run``, checked: not one of ``inputs``, not a
    folder, not named like a run folder, in a writable folder, and (unless ``overwrite`` or
    ``resume``) not already there.  Nothing is removed here: an older file is replaced only
    once the new run has written its first outputs (``run.results.ResultsFile``)."""
    out = Path(path)
    if out.suffix == RUN_SUFFIX:
        raise ParameterError(f"-o {out}: {RUN_SUFFIX} names a run folder (OUT.h5 keeps its logs "
                             f"and checkpoints in OUT{RUN_SUFFIX}); give a results file, e.g. "
                             f"{out.with_suffix('.h5')}")
    check_file_target(out, inputs)
    folder = out.with_suffix(RUN_SUFFIX)
    if folder.exists() and not folder.is_dir():
        raise ParameterError(f"-o {out}: its run folder {folder} is a file; move it or choose "
                             "another output")
    if resume:
        if not out.is_file():
            raise ParameterError(f"--resume {out}: no such results file")
        return out
    if out.exists() and not overwrite:
        raise ParameterError(f"-o {out}: exists; pass --overwrite to replace it (and its run "
                             f"folder {folder}) or choose another name")
    return out
