"""embodied_pet: the structural simulation framework's needs-driven pet, on a grid and in MuJoCo."""

__version__ = "0.1.0"
