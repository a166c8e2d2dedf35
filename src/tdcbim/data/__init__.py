"""Saved data: atomic files, MCAP logs, the tables built from them, and their audit.

Imports nothing from the model: what a log holds is read from the log. Its modules, each
importing only those below it (an import-linter contract in pyproject.toml):

    tables      the tables rebuilt from logs: aggregate, write, audit a saved table
    provenance  read_log: which job and config a log comes from; tables' provenance records
    audit       is a log whole: CRCs, index, statistics, schemas (beside catalog, contents)
    catalog     every table: its kind of log, columns, key and builder
    contents    does a log hold the numbers its config gives its job (seeds, sizes, steps)
    substance   do a log's numbers agree with each other (fitness and performance, best, curves)
    studies     the channels and table rows of the studies beyond the paper
    composition the channels and table rows of the composition read-outs (beside studies)
    best_curve  the channel and table rows of the best curve's re-evaluations (beside studies)
    rows        the rows of the paper's tables, from log messages
    logs        MCAP logs: channels and schemas, write, read, verify
    files       atomic output, a file's sha256
"""
