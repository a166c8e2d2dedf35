"""The claims table: each of the paper's claims beside our number, reproduced or not.

`results/summary.md` (and its CSV twin) has one row per claim: claim, paper value, ours
(mean, 95% CI, N), reproduced (yes / partly / no), and the commands that made it,
followed by the details behind each row. Built from the tables only.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from tdcbim.analysis import stats
from tdcbim.config import Config
from tdcbim.data.files import write_text
from tdcbim.data.tables import to_csv

COLUMNS = ["id", "claim", "paper", "ours", "N", "reproduced", "command"]
SHORT = {"reinforcers": "R", "experts": "E", "experts_selector": "E+S"}


def scale_text(cfg: Config, short: bool = False) -> str:
    ev, life = cfg.evolution, cfg.life
    text = f"{cfg.experiment.runs} runs x {ev.generations} generations, population {ev.population}"
    if short:
        return text
    return (
        f"{text}, childhood {life.childhood_steps:,} steps, adult {life.adult_steps:,} steps per sub-task, "
        f"{ev.reevaluations} elite re-evaluations; learning tests: {cfg.learning_test.repeats} per run x 6 "
        f"sub-tasks x {cfg.learning_test.steps:,} steps; seed {cfg.experiment.seed}"
    )


def c1_row(result: dict) -> dict:
    per = result["per"]
    conds = result["conditions"]
    own = "; ".join(f"{SHORT[c]} {per[c]['g90_own'].text(0)}" for c in conds)
    elite = "; ".join(f"{SHORT[c]} {per[c]['elite'].text(2)}" for c in conds)
    n = ", ".join(f"{SHORT[c]} {per[c]['g90_own'].n}" for c in conds)
    return {
        "id": "C1",
        "claim": "evolved reinforcers reach high fitness in fewer generations than evolved experts, "
        "which need fewer than experts + selector",
        "paper": "R ~5, E ~40, E+S ~80 generations (of 100)",
        "ours": f"generation of 90% of own final: {own}. Re-evaluated elites: {elite}",
        "N": n,
        "reproduced": result["verdict"],
        "command": "tdcbim evolve (one job per condition and run) -> tdcbim aggregate -> tdcbim summarize",
    }


def c1_details(result: dict) -> str:
    per, conds = result["per"], result["conditions"]
    lines = [
        "### C1: evolution speed",
        "",
        f"Common absolute level: {result['common_level']:.3f} (90% of the lowest final value).",
        "",
        "| condition | generations | final value | g90 (own) | g to common level | re-evaluated elite |",
        "|---|---|---|---|---|---|",
    ]
    for c in conds:
        p = per[c]
        lines.append(
            f"| {c} | {p['generations']} | {p['final'].text(3)} | {p['g90_own'].text(0)} | "
            f"{p['g_common'].text(0)} | {p['elite'].text(3)} |"
        )
    lines += [
        "",
        "Pairwise two-sided Mann-Whitney U p-values (per-run values):",
        "",
        "| pair | g90 of each run's own curve | re-evaluated elite |",
        "|---|---|---|",
    ]
    for (a, b), t in result["tests"].items():
        lines.append(f"| {a} vs {b} | {_p(t['g90'])} | {_p(t['elite'])} |")
    lines += [
        "",
        "Generations are counted from 0. The paper's numbers are read off its Figure 3a "
        "(100 generations, 10 runs); at a smaller scale only the order and the ratios compare.",
    ]
    return "\n".join(lines)


def _p(p: float) -> str:
    return "n/a" if not np.isfinite(p) else f"{p:.3g}"


def markdown(rows: list[dict], details: list[str], cfg: Config) -> str:
    head = [
        "# Claims of the paper, reproduced or not",
        "",
        f"Scale: {scale_text(cfg)}.",
        "",
        "| " + " | ".join(COLUMNS) + " |",
        "|" + "---|" * len(COLUMNS),
    ]
    body = ["| " + " | ".join(str(r[k]).replace("|", "/") for k in COLUMNS) + " |" for r in rows]
    return "\n".join(head + body + ["", "## Details", ""] + ["\n\n".join(details), ""])


def _cmd(*jobs: str) -> str:
    return " -> ".join(jobs)


def c2_row(result: dict) -> tuple[dict, str]:
    r = result["ratios"]
    short = {"flat": "matched", "flat_tuned": "tuned"}

    def ratio(key):
        return (">= " if key in result["first_window"] else "") + r[key].text(2)

    ours = "; ".join(
        f"{SHORT[h]} vs {short[f]} flat: {ratio((h, f, 0.9))}"
        for h in stats.C2_HIERARCHICAL
        for f in stats.C2_FLAT
        if (h, f, 0.9) in r
    )
    n = max((e.n for e in r.values()), default=0)
    row = {
        "id": "C2",
        "claim": "adult sub-tasks are learned faster by the hierarchy than by a flat learner",
        "paper": "~4x faster",
        "ours": f"speed-up to 90% of the flat learner's final level: {ours}",
        "N": f"{n} learning tests per condition",
        "reproduced": result["verdict"],
        "command": _cmd("tdcbim learn (per learner and run)", "tdcbim aggregate", "tdcbim summarize"),
    }
    lines = [
        "### C2: adult learning speed",
        "",
        "Speed-up = steps the flat learner needs to reach a fraction of its own final "
        'performance / steps the hierarchy needs to reach that level (> 1: faster). ">=": the '
        "hierarchy was at that level in its first window, so the ratio is a lower bound.",
        "",
        "| hierarchy | flat baseline | 50% level | 90% level |",
        "|---|---|---|---|",
    ]
    for h in stats.C2_HIERARCHICAL:
        for f in stats.C2_FLAT:
            if (h, f, 0.5) in r:
                lines.append(f"| {h} | {f} | {ratio((h, f, 0.5))} | {ratio((h, f, 0.9))} |")
    lines += ["", "Final performance (mean of the last tenth of the windows):", "", "| learner | final |", "|---|---|"]
    lines += [f"| {c} | {e.text(3)} |" for c, e in sorted(result["finals"].items())]
    return row, "\n".join(lines)


def c3_c4_rows(result: dict, periods: dict) -> tuple[list[dict], str]:
    cmd = _cmd("tdcbim learn --condition reinforcers", "tdcbim aggregate", "tdcbim summarize")
    n = f"{result['n']} childhoods"
    (p0, l0), (p1, l1) = periods["childhood_start"], periods["childhood_end"]
    rows = [
        {
            "id": "C3",
            "claim": "at the end of childhood a different expert is selected for each track colour",
            "paper": "one expert per colour (Figure 4b)",
            "ours": f"NMI(colour in view; expert) start {result['nmi_start'].text(2)}, "
            f"end {result['nmi_end'].text(2)}; "
            f"three colours to three experts at the end in {result['distinct']:.0%} of childhoods",
            "N": n,
            "reproduced": stats.c3_verdict(result),
            "command": cmd,
        },
        {
            "id": "C4",
            "claim": "childhood behaviour turns from random to structured, cyclic exploration",
            "paper": "random at the start, cyclic on the track at the end (Figure 4a, b)",
            "ours": f"time with track in view start {result['track_start'].text(2)}, "
            f"end {result['track_end'].text(2)}; "
            f"path periodicity (autocorrelation peak) start {p0:.2f} (lag {l0}), "
            f"end {p1:.2f} (lag {l1}), one traced life",
            "N": f"{n}; 1 trace",
            "reproduced": stats.c4_verdict(result, p0, p1),
            "command": cmd + "; tdcbim trace",
        },
    ]
    details = "\n".join(
        [
            "### C3, C4: childhood",
            "",
            "Start and end: the first and the last tenth of each childhood's record windows. NMI: mutual "
            "information between the dominant track colour in view (R, G, B; steps with no track in view left out) "
            "and the picked expert, divided by the mean of the two entropies.",
            "",
            f"- NMI gain (end - start, paired): {result['nmi_gain'].text(3)}",
            f"- time with track in view, gain: {result['track_gain'].text(3)}",
            f"- periodicity of the traced path: start {p0:.3f} at lag {l0}, end {p1:.3f} at lag {l1} steps",
        ]
    )
    return rows, details


def c5_row(rates: np.ndarray, switching: dict, condition: str) -> tuple[dict, str]:
    mean = np.nanmean(rates, axis=0) if rates.size else np.full(6, np.nan)
    sw = ", ".join(f"{k[-1]}: {v:.1f}" for k, v in sorted(switching.items()))
    row = {
        "id": "C5",
        "claim": "each adult sub-task is solved, by switching experts at colour junctions",
        "paper": "all six solved (Figure 4c-h)",
        "ours": f"{condition} last-window success rate per sub-task "
        + ", ".join(f"{v:.2f}" for v in mean)
        + f"; switch ratio at colour changes per traced sub-task {sw}",
        "N": f"{len(rates)} learning tests; 1 trace",
        "reproduced": stats.c5_verdict(rates, switching),
        "command": _cmd("tdcbim learn", "tdcbim trace", "tdcbim summarize"),
    }
    details = "\n".join(
        [
            "### C5: adult sub-tasks",
            "",
            "Success rate: share of the trials ending in the last window of a learning test that reached the "
            "target (the rest timed out). Switch ratio: P(the picked expert changes | the dominant colour in view "
            "changed within 2 steps) / P(it changes | it did not), in the traced last steps of each sub-task "
            "(inf: every switch is at a colour change; nan: no switch).",
            "",
            "| sub-task | success rate (mean over tests) | switch ratio |",
            "|---|---|---|",
        ]
        + [f"| {k + 1} | {mean[k]:.3f} | {switching.get(f'task_{k + 1}', float('nan')):.2f} |" for k in range(6)]
    )
    return row, details


def write(tables: dict[str, pd.DataFrame], cfg: Config, md_path, csv_path) -> list[dict]:
    """The claims table from whichever tables exist (a claim whose tables are missing is
    reported as not run)."""
    seed = cfg.experiment.seed
    rows, details = [], []
    if "evolution" in tables:
        result = stats.c1(tables["evolution"], tables["elites"], seed=seed)
        rows.append(c1_row(result))
        details.append(c1_details(result))
    if "learning" in tables:
        row, text = c2_row(stats.c2(tables["learning"], seed=seed))
        rows.append(row)
        details.append(text)
    if "childhood" in tables and "traces" in tables:
        tr = tables["traces"]
        periods = {
            seg: stats.periodicity(tr[tr.segment == seg].x.to_numpy(), tr[tr.segment == seg].y.to_numpy())
            for seg in ("childhood_start", "childhood_end")
        }
        r, text = c3_c4_rows(stats.c3_c4(tables["childhood"], seed=seed), periods)
        rows += r
        details.append(text)
    if "learning" in tables and "traces" in tables:
        row, text = c5_row(
            stats.success_rates(tables["learning"], "reinforcers"),
            stats.junction_switching(tables["traces"]),
            "reinforcers",
        )
        rows.append(row)
        details.append(text)
    write_text(md_path, markdown(rows, details, cfg))
    write_text(csv_path, to_csv(pd.DataFrame(rows, columns=COLUMNS)))
    return rows
