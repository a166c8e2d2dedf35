"""Analysis of saved tables: statistics, the paper's claims, figures. Never simulates.

Imports nothing from the model or the experiments."""
