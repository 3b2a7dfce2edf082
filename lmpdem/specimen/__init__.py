"""Concrete specimens: outlines, grading curves and the filling recipe, packing, plate layers, bonding into a scene."""
