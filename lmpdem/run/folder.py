"""The run folder of a results file (``OUT.h5`` -> ``OUT.run/``): created, checked, locked and
cleared in one place, so a run never writes into, or deletes from, a folder lmpdem did not make.

* Made with ``mkdir`` and marked (``MARKER``); an existing folder is used only if it is a real
  folder (not a symlink), owned by this user, not writable by others, and either carries the
  marker or is empty.  Anything else is refused with one line (a user's ``thesis.run/`` stays).
* One advisory lock per results file (``flock`` on ``OUT.run/.lock``), held from before the
  packing to the end of the run: a second run on the same file is refused at once.
* ``clear`` removes only the files lmpdem writes there (``OWN_FILES``), nothing else.
Only rank 0 of an MPI run checks and locks; the other ranks only make sure the folder exists.
"""
from __future__ import annotations

import fcntl
import json
import os
import stat
from pathlib import Path

from ..errors import ParameterError

MARKER = ".lmpdem-run"
LOCK = ".lock"
BALLAST = ".reserve"   # the results file's reserve of disk space while the run goes on


def own_files() -> tuple[str, ...]:
    """Names (and name stems: ``NAME.*`` too) of what a run writes into its folder."""
    from ..engine.deck import DATA_NAME
    from ..engine.runtime import PLUGIN_NAME
    from ..engine.laws import BREAK_LOG
    from .reporters import DUMP_NAME, Checkpoint

    return (BREAK_LOG, DUMP_NAME, DATA_NAME, BALLAST, "log.lammps", PLUGIN_NAME, *Checkpoint.NAMES)


class RunFolder:
    """The folder beside results file ``results`` (``results`` with suffix .run, or ``path``)."""

    def __init__(self, results, path=None, rank: int = 0):
        self.results = Path(results)
        self.path = Path(path) if path is not None else self.results.with_suffix(".run")
        self.rank = rank
        self._lock_fd: int | None = None
        self._made = False

    # -- opening ----------------------------------------------------------------------------
    def open(self) -> "RunFolder":
        """Create or adopt the folder and take the results file's lock (idempotent)."""
        if self._lock_fd is not None:
            return self
        if self.rank != 0:
            self.path.mkdir(parents=True, exist_ok=True)
            return self
        self._make()
        fd = os.open(self.path / LOCK, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o600)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.read(fd, 64).decode(errors="replace").strip() or "?"
            os.close(fd)
            raise ParameterError(f"-o {self.results}: another lmpdem run (pid {holder}) is writing "
                                 "it; wait for it to end or choose another output") from None
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._lock_fd = fd
        return self

    def _make(self) -> None:
        p = self.path
        if p.is_symlink():
            raise ParameterError(f"run folder {p} is a symbolic link; lmpdem writes only into a "
                                 "folder it made: remove the link or choose another -o")
        try:
            p.parent.mkdir(parents=True, exist_ok=True)
            os.mkdir(p, 0o755)
            self._made = True
        except FileExistsError:
            pass
        st = os.lstat(p)
        if not stat.S_ISDIR(st.st_mode):
            raise ParameterError(f"run folder {p} exists and is not a folder: move it or choose "
                                 "another -o")
        if st.st_uid != os.geteuid() or st.st_mode & stat.S_IWOTH:
            raise ParameterError(f"run folder {p} belongs to another user or anyone can write in "
                                 "it; lmpdem will not run in it: choose another -o")
        marker = p / MARKER
        if not marker.is_file():
            # empty, or holding only what a run writes (a folder of a version before the marker)
            if any(e.name != LOCK and not _own(e.name) for e in os.scandir(p)):
                raise ParameterError(f"run folder {p} exists and was not made by lmpdem (no "
                                     f"{MARKER} in it); nothing in it is touched: move it or "
                                     "choose another -o")
            fd = os.open(marker, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o644)
            os.write(fd, json.dumps({"results": self.results.name}).encode())
            os.close(fd)

    def close(self) -> None:
        """Release the lock; a folder this call made that holds nothing of a run is removed."""
        if self._lock_fd is None:
            return
        if self._made and {e.name for e in os.scandir(self.path)} <= {MARKER, LOCK}:
            for name in (MARKER, LOCK):
                (self.path / name).unlink(missing_ok=True)
            self.path.rmdir()
        os.close(self._lock_fd)
        self._lock_fd = None

    def __enter__(self):
        return self.open()

    def __exit__(self, *exc):
        self.close()

    # -- contents ---------------------------------------------------------------------------
    @property
    def ballast(self) -> Path:
        """The file that holds the results file's reserve of disk space (``ResultsFile``)."""
        return self.path / BALLAST

    def clear(self) -> None:
        """A fresh run starts without the logs, dumps and checkpoints of an earlier run here
        (only lmpdem's own files are removed)."""
        if self.rank != 0:
            return
        for e in os.scandir(self.path):
            if _own(e.name) and not e.is_dir(follow_symlinks=False):
                os.unlink(e.path)

    def cut_back(self, step: int) -> None:
        """The break log and the dump without what a killed run wrote after ``step`` (its last
        checkpoint), so a resumed run appends to them from there."""
        from ..engine.laws import BREAK_LOG
        from .reporters import DUMP_NAME

        _cut_after(self.path / BREAK_LOG, step, lambda line: int(line.split()[0]))
        _cut_dump(self.path / DUMP_NAME, step)


def _own(name: str) -> bool:
    """A file a run writes into its folder (``own_files``: a name, or a name and a suffix)."""
    return any(name == own or name.startswith(own + ".") for own in own_files())


def _cut_after(path: Path, step: int, step_of) -> None:
    """Drop the lines of a step-ordered log written after ``step``; comment lines stay."""
    if not path.is_file():
        return
    lines = path.read_text().splitlines(keepends=True)
    keep = [ln for ln in lines if ln.startswith("#") or not ln.strip() or step_of(ln) <= step]
    path.write_text("".join(keep))


def _cut_dump(path: Path, step: int) -> None:
    """Drop the frames of a LAMMPS text dump written after ``step``."""
    if not path.is_file():
        return
    text = path.read_text()
    frames = text.split("ITEM: TIMESTEP\n")
    keep = [f for f in frames[1:] if int(f.split("\n", 1)[0]) <= step]
    path.write_text(frames[0] + "".join("ITEM: TIMESTEP\n" + f for f in keep))
