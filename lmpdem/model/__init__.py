"""What is simulated: materials, the contact law in closed form, phases, the scene, the stability limit of its network (no LAMMPS here)."""
