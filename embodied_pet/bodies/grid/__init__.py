"""The paper's 2D grid world and the grid pet."""
