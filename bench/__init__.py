"""The benchmark suite (bench/report.md), a client of the lmpdem package: each script runs from
the repository root as a module, e.g. ``.venv/bin/python -m bench.run --quick``."""
