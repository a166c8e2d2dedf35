"""Saved data: atomic files, MCAP logs, the tables built from them, and their audit.

Imports nothing from the model: what a log holds is read from the log.
"""

# The tables built from logs, in the order the workflow lists them (tables.BUILDERS has
# one builder each). Here, not in tables.py, so that the command line names them without
# importing pandas.
TABLES = ("evolution", "elites", "learning", "childhood", "traces")
# The tables of the studies beyond the paper (data/beyond.py), after them in tables.BUILDERS
BEYOND_TABLES = ("beyond_arms", "beyond_childhood")
