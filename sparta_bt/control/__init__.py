"""Motion: the likelihood of a step's goal, the QP controller that maximises it, and smoothing."""
