"""Benchmarks of the plugin's LAMMPS styles (bench/plugin_speed.md)."""
