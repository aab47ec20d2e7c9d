"""The pet's step library (S0..S4 of the paper), defined once for every body."""
