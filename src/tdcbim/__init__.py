"""TD-CB-IM: temporal-difference competence-based intrinsic motivation."""

__version__ = "0.1.0"
