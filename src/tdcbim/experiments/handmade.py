"""The hand-made reinforcers: the workflow's positive control (learner `handmade`).

Three reinforcers written by hand, not evolved, one per track colour (the file
handmade_reinforcers.csv beside this module says how they are made). A `handmade` learner
lives the same life as an evolved `reinforcers` elite, on the same seeds: a childhood, then
the adult sub-tasks. It tells whether the mechanism (one expert per colour, C3; structured
exploration, C4; composition at junctions, C5) works independently of evolution.
"""

from __future__ import annotations

import csv
from importlib.resources import files

import numpy as np

from tdcbim.constants import COLOUR_NAMES, N_INPUTS

FILE = "handmade_reinforcers.csv"


def handmade_genome(n_experts: int) -> np.ndarray:
    """The hand-made reinforcers as a `reinforcers` genome (n_experts x N_INPUTS genes)."""
    text = files("tdcbim.experiments").joinpath(FILE).read_text()
    rows = list(csv.reader(line for line in text.splitlines() if not line.startswith("#")))
    header, body = rows[0], rows[1:]
    if len(header) != 2 + N_INPUTS or any(len(r) != len(header) for r in body):
        raise ValueError(f"{FILE}: expected expert, colour and {N_INPUTS} input columns")
    if [r[1] for r in body] != list(COLOUR_NAMES[1:]):
        raise ValueError(f"{FILE}: expected one reinforcer per track colour, in the order red, green, blue")
    if n_experts != len(body):
        raise ValueError(
            f"the hand-made reinforcers are {len(body)} (one per track colour); life.n_experts is {n_experts}"
        )
    return np.array([[float(v) for v in r[2:]] for r in body]).ravel()
