"""How LAMMPS runs a scene: numerical settings, the law objects, the deck, the engine (the only code that calls the lammps module) and the run loop."""
