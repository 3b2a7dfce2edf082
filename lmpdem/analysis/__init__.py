"""Figures (and, later, the micro-level analyses) of results files."""
