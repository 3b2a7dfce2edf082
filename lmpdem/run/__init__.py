"""A uniaxial test composed of parts: plate loading, observables, reporters, the results file and its summary."""
