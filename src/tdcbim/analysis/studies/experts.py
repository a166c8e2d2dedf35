"""Many experts: the hand-made reinforcers repeated, and random reinforcers, with 3, 6
and 12 experts under td; each arm is compared with the same reinforcers with 3 experts.

    M1, M3   does the selector still specialise with more experts?
    M2, M4   adult fitness and learning speed with more experts
(M1-M2: the hand-made reinforcers repeated, M3-M4: random reinforcers.)

Its own values of each unit, at the end of childhood (`choice`):
    entropy_end   the mean over R, G, B of the entropy (bits) of the picked expert given
                  that colour in view (0: one expert per colour)
    match_end     (hand-made reinforcers) the share of the R, G, B picks that go to an
                  expert whose reinforcer rewards the colour in view
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from tdcbim.analysis.claims.c3_c4 import edge_windows
from tdcbim.analysis.stats import entropy
from tdcbim.analysis.studies.common import compare, details, metrics, present, ratio, row

__all__ = ["KINDS", "METRICS", "NEEDS", "choice", "compute", "details", "metrics", "pairs", "rows"]

NEEDS = ("beyond_arms", "learning", "beyond_childhood")
KINDS = {"handmade": "hand-made reinforcers repeated", "random": "random reinforcers"}
# in the order the metrics file and the figure list them
METRICS = ("nmi_end", "entropy_end", "match_end", "distinct", "track_end", "fitness", "steps90", "final")


def _entropy_bits(counts: np.ndarray) -> float:
    return entropy(counts / counts.sum(), base=2) if counts.sum() > 0 else 0.0


def choice(picks: np.ndarray, td, r, colours: np.ndarray) -> dict[str, np.ndarray]:
    """entropy_end and match_end of each unit (module docstring). picks: (units, windows,
    4, E); colours: (E,) the colour each expert's reinforcer rewards, -1 where none."""
    _, last = edge_windows(picks.shape[1])
    end = picks[:, last, 1:, :].sum(axis=1)  # (units, R G B, E)
    own = colours[None, None, :] == np.arange(1, 4)[None, :, None]
    match = ratio((end * own).sum(axis=(1, 2)), end.sum(axis=(1, 2)))
    if not (colours > 0).any():
        match[:] = np.nan
    return {"entropy_end": np.array([np.mean([_entropy_bits(c) for c in u]) for u in end]), "match_end": match}


def pairs(arms: pd.DataFrame) -> list[tuple[str, str | None]]:
    """(arm, its reference arm or None): the plain arms (no unlearnable expert) under td,
    each against its reinforcers with 3 experts, named kind_td or kind_td_<experts>."""
    spec = arms.drop_duplicates("arm").set_index("arm")
    out = []
    for kind in KINDS:
        plain = spec[(spec.reinforcers == kind) & (spec.signal == "td") & (spec.unlearnable == "none")]
        counts = sorted(plain.experts)
        names = {n: f"{kind}_td" + ("" if n == 3 else f"_{n}") for n in counts}
        out += [(names[n], None if n == 3 else names[3]) for n in counts if 3 in names]
    return present(out, arms)


def compute(tables: Mapping[str, pd.DataFrame], seed: int = 0) -> dict:
    """Every arm's values, estimates and differences from 3 experts (common.compare)."""
    return compare(tables, "experts", METRICS, pairs(tables["beyond_arms"]), seed, choice)


def _short(arm: str) -> str:
    """An arm as its rows name it: by its number of experts."""
    last = arm.rsplit("_", 1)[-1]
    return f"{last} experts" if last.isdigit() else "3 experts"


def rows(result: dict) -> list[dict]:
    """M1-M4 (module docstring)."""
    out = []
    for i, (kind, who) in enumerate(KINDS.items()):
        group = [a for a in result["arms"] if a.startswith(kind + "_")]
        spec = (
            ("nmi_end", "entropy_end", "match_end", "distinct")
            if kind == "handmade"
            else ("nmi_end", "entropy_end", "distinct")
        )
        question = f"{who}: does the selector still specialise with more experts?"
        out += row(result, f"M{2 * i + 1}", question, group, spec, name=_short)
        question = f"{who}: adult fitness and learning speed with more experts"
        out += row(result, f"M{2 * i + 2}", question, group, ("fitness", "steps90"), name=_short)
    return out
