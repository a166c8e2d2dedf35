"""The model: the arena, the robot, the learners (eqs. 1-4) and one life, in two implementations (reference, kernel).

Imports nothing from experiments, data or analysis."""
