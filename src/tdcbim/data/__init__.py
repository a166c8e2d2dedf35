"""Saved data: atomic files, MCAP logs, the tables built from them, and their audit.

Imports nothing from the model: what a log holds is read from the log."""
