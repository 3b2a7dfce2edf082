"""The single-rank packing process of an MPI run (``packing._pack_beside_mpi``):
``python -m lmpdem.specimen.pack_worker JOB`` packs the pickled (outline, diameters, material,
settings) of JOB into the packing cache."""
import pickle
import sys
from pathlib import Path

from .packing import pack

if __name__ == "__main__":
    pack(*pickle.loads(Path(sys.argv[1]).read_bytes()))
