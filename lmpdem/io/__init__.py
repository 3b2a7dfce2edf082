"""Files in and out: scene files (TOML), deck export for command-line LAMMPS, run plans."""
