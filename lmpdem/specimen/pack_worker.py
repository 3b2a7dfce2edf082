"""The single-rank packing process of an MPI run (``packing._pack_beside_mpi``):
``python -m lmpdem.specimen.pack_worker JOB`` packs the (outline, diameters, material, settings)
of JOB (an npz file of data only: ``packing.write_job``) into the packing cache."""
import sys

from .packing import pack, read_job

if __name__ == "__main__":
    pack(*read_job(sys.argv[1]))
