"""A packing made beside an MPI run: under mpiexec rank 0 starts one single-rank process
(``python -m lmpdem.specimen.packing_job JOB``) that packs the (outline, diameters, material,
settings) of JOB (an npz file of data only: ``write_job``) into the packing cache, and every
rank reads it from there."""
from __future__ import annotations

import dataclasses
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

from ..engine.runtime import launch_rank, launch_size
from ..errors import LmpdemError
from ..model.material import Material
from .geometry import Outline
from .packing import Packing, PackingSettings, cache_path, cached, pack, read_cache


def pack_for_run(outline: Outline, diameters, material: Material,
                 settings: PackingSettings = PackingSettings()) -> Packing:
    """``packing.pack`` in this process, or under mpiexec beside it (``pack_beside_mpi``)."""
    diameters = np.asarray(diameters, dtype=float)
    if launch_size() <= 1:
        return pack(outline, diameters, material, settings)
    hit = cached(outline, diameters, material, settings)
    if hit is not None:
        return hit
    return pack_beside_mpi(outline, diameters, material, settings, cache_path(outline, diameters, material, settings))


def pack_beside_mpi(outline, diameters, material, settings, path: Path) -> Packing:
    """Under mpiexec the packing is made by one single-rank process that rank 0 starts, and
    every rank reads it from the cache: LAMMPS' growing-radius atom style fails across ranks
    (a message-size mismatch in its border exchange, with the wheel ``engine.runtime.LAMMPS_WHEEL``
    names)."""
    import subprocess
    import tempfile

    # named for this MPI job (its ranks share the launcher's proxy as parent process)
    failed = path.with_suffix(f".{os.getppid()}.failed")
    if launch_rank() == 0:
        fd, job = tempfile.mkstemp(prefix=f"{path.stem}.", suffix=".job.npz", dir=path.parent)
        with open(fd, "wb") as f:
            write_job(f, outline, diameters, material, dataclasses.replace(settings, cache=True))
        env = {k: v for k, v in os.environ.items() if not k.startswith(("PMI", "OMPI", "PMIX", "HYDRA", "MPI"))}
        done = subprocess.run([sys.executable, "-m", "lmpdem.specimen.packing_job", job], env=env)
        os.unlink(job)
        if done.returncode != 0:
            failed.write_text(f"exit status {done.returncode}")
    while not path.is_file() and not failed.is_file():
        time.sleep(0.2)
    if failed.is_file():
        raise LmpdemError(f"packing {path.name} failed in its single-rank process ({failed.read_text()})")
    p = read_cache(path, diameters, outline)
    if p is None:
        raise LmpdemError(f"packing {path} could not be read after it was made")
    return Packing(p.positions, p.radii, p.unbalanced, p.steps, cached=False)


def write_job(f, outline, diameters, material, settings) -> None:
    """A packing job as data (NumPy's npz without pickles: nothing in it is executed)."""
    spec = {name: dataclasses.asdict(obj) for name, obj in
            (("outline", outline), ("material", material), ("settings", settings))}
    np.savez(f, diameters=np.asarray(diameters, float), spec=np.array(json.dumps(spec)))


def read_job(path) -> tuple:
    """(outline, diameters, material, settings) of a job written by ``write_job``."""
    with np.load(path, allow_pickle=False) as z:
        spec = json.loads(str(z["spec"]))
        diameters = np.array(z["diameters"])
    return (Outline(**spec["outline"]), diameters, Material(**spec["material"]),
            PackingSettings(**spec["settings"]))




if __name__ == "__main__":
    pack(*read_job(sys.argv[1]))
