"""The claims table: each of the paper's claims beside our number, reproduced or not.

`results/summary.md` (and its CSV twin) has one row per claim: claim, paper value, ours
(mean, 95% CI, N), reproduced (yes / partly / no), and the commands that made it,
followed by the details behind each row. Built from the tables only.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from . import stats
from .config import Config
from .files import write_text
from .tables import to_csv

COLUMNS = ["id", "claim", "paper", "ours", "N", "reproduced", "command"]
SHORT = {"reinforcers": "R", "experts": "E", "experts_selector": "E+S"}


def scale_text(cfg: Config, short: bool = False) -> str:
    ev, life = cfg.evolution, cfg.life
    text = f"{cfg.experiment.runs} runs x {ev.generations} generations, population {ev.population}"
    if short:
        return text
    return (f"{text}, childhood {life.childhood_steps:,} steps, adult {life.adult_steps:,} steps per sub-task, "
            f"{ev.reevaluations} elite re-evaluations, seed {cfg.experiment.seed}")


def c1_row(result: dict) -> dict:
    per = result["per"]
    conds = result["conditions"]
    own = "; ".join(f"{SHORT[c]} {per[c]['g90_own'].text(0)}" for c in conds)
    elite = "; ".join(f"{SHORT[c]} {per[c]['elite'].text(2)}" for c in conds)
    n = ", ".join(f"{SHORT[c]} {per[c]['g90_own'].n}" for c in conds)
    return {"id": "C1",
            "claim": "evolved reinforcers reach high fitness in fewer generations than evolved experts, "
                     "which need fewer than experts + selector",
            "paper": "R ~5, E ~40, E+S ~80 generations (of 100)",
            "ours": f"generation of 90% of own final: {own}. Re-evaluated elites: {elite}",
            "N": n, "reproduced": result["verdict"],
            "command": "tdcbim evolve (one job per condition and run) -> tdcbim aggregate -> tdcbim summarize"}


def c1_details(result: dict) -> str:
    per, conds = result["per"], result["conditions"]
    lines = ["### C1: evolution speed", "",
             f"Common absolute level: {result['common_level']:.3f} (90% of the lowest final value).", "",
             "| condition | generations | final value | g90 (own) | g to common level | re-evaluated elite |",
             "|---|---|---|---|---|---|"]
    for c in conds:
        p = per[c]
        lines.append(f"| {c} | {p['generations']} | {p['final'].text(3)} | {p['g90_own'].text(0)} | "
                     f"{p['g_common'].text(0)} | {p['elite'].text(3)} |")
    lines += ["", "Pairwise two-sided Mann-Whitney U p-values (per-run values):", "",
              "| pair | g90 of each run's own curve | re-evaluated elite |", "|---|---|---|"]
    for (a, b), t in result["tests"].items():
        lines.append(f"| {a} vs {b} | {_p(t['g90'])} | {_p(t['elite'])} |")
    lines += ["", "Generations are counted from 0. The paper's numbers are read off its Figure 3a "
              "(100 generations, 10 runs); at a smaller scale only the order and the ratios compare."]
    return "\n".join(lines)


def _p(p: float) -> str:
    return "n/a" if not np.isfinite(p) else f"{p:.3g}"


def markdown(rows: list[dict], details: list[str], cfg: Config) -> str:
    head = ["# Claims of the paper, reproduced or not", "",
            f"Scale: {scale_text(cfg)}.", "",
            "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    body = ["| " + " | ".join(str(r[k]).replace("|", "/") for k in COLUMNS) + " |" for r in rows]
    return "\n".join(head + body + ["", "## Details", ""] + ["\n\n".join(details), ""])


def write(evo: pd.DataFrame, elites: pd.DataFrame, cfg: Config, md_path, csv_path) -> list[dict]:
    result = stats.c1(evo, elites, seed=cfg.experiment.seed)
    rows = [c1_row(result)]
    write_text(md_path, markdown(rows, [c1_details(result)], cfg))
    write_text(csv_path, to_csv(pd.DataFrame(rows, columns=COLUMNS)))
    return rows
