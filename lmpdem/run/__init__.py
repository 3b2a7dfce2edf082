"""A test = specimen + apparatus + protocol, with observables, reporters, the results file and its summary."""
