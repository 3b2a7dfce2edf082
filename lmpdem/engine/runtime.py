"""Loading the LAMMPS library from the PyPI wheel, and locating lmpdem's own plugin.

The wheel's ``liblammps.so`` needs ``libmpi.so.12`` from the ``mpich`` wheel, but its RPATH does
not reach the virtual environment's ``lib/`` where that library lives.  Loading it once with
``RTLD_GLOBAL`` before the first ``lammps.lammps()`` makes ``import lmpdem`` work with no
environment variables set (docs/plugin.md).
"""
from __future__ import annotations

import ctypes
import gc
import os
import shutil
import sys
from functools import lru_cache
from importlib import metadata
from pathlib import Path

from ..errors import LmpdemError

#: The LAMMPS build lmpdem and its plugin are made for (``lammps.__version__`` / ``version()``).
LAMMPS_VERSION = 20250722
LAMMPS_WHEEL = "2025.7.22.4.0"
PLUGIN_NAME = "lmpdemplugin.so"


class RuntimeSetupError(LmpdemError, RuntimeError):
    """The LAMMPS runtime (wheel, MPI library or plugin) is missing or of the wrong version."""


def _dist_file(dist: str, suffix: str) -> Path | None:
    try:
        files = metadata.files(dist) or []
    except metadata.PackageNotFoundError:
        return None
    for f in files:
        if str(f).replace("\\", "/").endswith(suffix):
            return Path(f.locate()).resolve()
    return None


@lru_cache(maxsize=None)
def preload_mpi() -> Path | None:
    """Load ``libmpi.so.12`` of the mpich wheel into the global symbol namespace (idempotent).

    Returns the loaded path, or None if MPI is already provided by the process (mpi4py imported,
    or a system MPI on the loader path)."""
    if "mpi4py.MPI" in sys.modules:
        return None
    lib = _dist_file("mpich", "libmpi.so.12")
    if lib is None:
        try:
            ctypes.CDLL("libmpi.so.12", mode=ctypes.RTLD_GLOBAL)
            return None
        except OSError as exc:
            raise RuntimeSetupError(
                "libmpi.so.12 not found: install lmpdem's dependencies (`pip install lammps[mpi]`)"
            ) from exc
    ctypes.CDLL(str(lib), mode=ctypes.RTLD_GLOBAL)
    return lib


def lammps_module():
    """The ``lammps`` Python module, with MPI preloaded and its version checked."""
    preload_mpi()
    import lammps

    if getattr(lammps, "__version__", None) != LAMMPS_VERSION:
        raise RuntimeSetupError(
            f"lmpdem needs LAMMPS {LAMMPS_VERSION} (wheel {LAMMPS_WHEEL}); "
            f"found lammps.__version__ = {getattr(lammps, '__version__', None)}"
        )
    return lammps


def launch_rank() -> int:
    """This process's rank in its MPI launch, from the launcher's environment (0 without one)."""
    for var in ("PMI_RANK", "OMPI_COMM_WORLD_RANK", "PMIX_RANK"):
        if var in os.environ:
            return int(os.environ[var])
    return 0


def launch_size() -> int:
    """The number of processes of this process's MPI launch, from the launcher's environment."""
    for var in ("PMI_SIZE", "OMPI_COMM_WORLD_SIZE"):
        if var in os.environ:
            return int(os.environ[var])
    return 1


def finalize_mpi() -> None:
    """End MPI in this process if LAMMPS started it and nothing ended it.  Once, at exit, on
    every rank of an MPI launch, after the last LAMMPS instance is closed: MPICH's launcher
    takes a rank that exits without MPI_Finalize for a failed one and kills the ranks still
    running (a finished 2-rank run then exited with status 9, its other rank cut off)."""
    if "lammps" not in sys.modules:
        return
    gc.collect()    # LAMMPS instances nobody holds close now, while MPI still runs
    mpi = ctypes.CDLL(None)
    if not hasattr(mpi, "MPI_Finalize"):
        return
    started, ended = ctypes.c_int(0), ctypes.c_int(0)
    mpi.MPI_Initialized(ctypes.byref(started))
    mpi.MPI_Finalized(ctypes.byref(ended))
    if started.value and not ended.value:
        mpi.MPI_Finalize()


def new_lammps(args: list[str] | None = None, comm=None):
    """A new LAMMPS instance writing no log or screen output unless ``args`` ask for it."""
    lammps = lammps_module()
    cmdargs = ["-log", "none", "-screen", "none", "-nocite"] + list(args or [])
    lmp = lammps.lammps(cmdargs=cmdargs, comm=comm) if comm is not None else lammps.lammps(cmdargs=cmdargs)
    return lmp


def plugin_path() -> Path:
    """Path of lmpdem's compiled LAMMPS plugin (bond/pair styles and energy fixes): the one
    installed with the package, checked against the SHA-256 digest its build wrote beside it.

    ``LMPDEM_PLUGIN`` overrides the location (for a plugin built elsewhere; not checked)."""
    env = os.environ.get("LMPDEM_PLUGIN")
    path = Path(env).resolve() if env else Path(__file__).resolve().parents[1] / "_lib" / PLUGIN_NAME
    if not path.is_file():
        raise RuntimeSetupError(
            f"lmpdem's LAMMPS plugin is missing at {path}: reinstall the package "
            "(`pip install .` builds it with g++ against the lammps wheel's headers)"
        )
    if not env:
        st = path.stat()
        _check_digest(path, st.st_mtime_ns, st.st_size)
    return path


@lru_cache(maxsize=4)
def _check_digest(path: Path, mtime_ns: int, size: int) -> None:
    """The installed plugin is the file its build made (once per process and file version)."""
    import hashlib

    want = path.with_name(path.name + ".sha256")
    if not want.is_file():
        raise RuntimeSetupError(f"lmpdem's LAMMPS plugin {path} has no digest file ({want.name}) "
                                "beside it: reinstall the package")
    got = hashlib.sha256(path.read_bytes()).hexdigest()
    if want.read_text().split()[:1] != [got]:
        raise RuntimeSetupError(f"lmpdem's LAMMPS plugin {path} does not match the digest its "
                                f"build wrote ({want.name}): reinstall the package")


def _venv_tool(name: str, what: str) -> Path:
    """A console script of this interpreter's environment (the venv's bin/), else from PATH."""
    exe = Path(sys.executable).with_name(name)
    if exe.is_file():
        return exe
    found = shutil.which(name)
    if found is None:
        raise RuntimeSetupError(f"{what} is not on PATH")
    return Path(found)


def lmp_executable() -> Path:
    """The ``lmp`` binary shipped by the lammps wheel."""
    return _venv_tool("lmp", "the `lmp` binary of the lammps wheel")


def mpiexec_executable() -> Path:
    """``mpiexec`` of the mpich wheel (hydra launcher)."""
    return _venv_tool("mpiexec", "mpiexec (mpich wheel)")


@lru_cache(maxsize=None)
def cpu_flags() -> frozenset[str]:
    """The CPU's feature flags (/proc/cpuinfo; empty where unreadable): the bond style's
    ``kernel auto`` takes its widest vector kernel from the same features (avx2, avx512f)."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    return frozenset(line.split(":", 1)[1].split())
    except OSError:
        pass
    return frozenset()
