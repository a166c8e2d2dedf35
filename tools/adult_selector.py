"""The adult selector's levers on a published run's final elites, without evolving again.

    python tools/adult_selector.py docs/results/paper
    python tools/adult_selector.py docs/results/paper --variant learning.selector_critic_lr_adult=0.1 \
        --variant "life.adult_steps=100000;learning.selector_actor_lr_adult=3"
    python tools/adult_selector.py docs/results/paper --variant learning.adult_selector=option

For each final elite of the reinforcers and the experts (their evolution logs under
FOLDER/evolution/, the compose stage's config under FOLDER/config/), on its first
re-evaluation seed: one childhood, then the adult phase as published and under each
variant. A variant changes only keys of the adult phase (ADULT_KEYS), so every variant of
a life has the childhood the published one had. Per condition and variant it prints the
mean over runs of:
    fitness    the hierarchy's fitness under the variant (its learning time included)
    gain       fitness / the best single expert's (forced to act every step, as published)
    first      the performance in the first record window of the adult phase, where the
               selector, from random weights, picks at random
    last       the performance in the last record window: what the selector reaches
               once it has learned
    last_gain  last / the best single expert's
    frozen     a read-out: each sub-task's selector as it ended the adult phase, frozen, on
               the sub-task again for the colour maps' steps (two trial timeouts), with the
               paper's roulette pick
    greedy     the same read-out with its largest output acting (not the paper's pick)
    greedy_gain  greedy / the best single expert's, comparable to the best colour map's
               gain, a reference and not a ceiling (map_gain_<condition> in the run's
               metrics.csv)
The composition table's colour maps bound what a fixed colour rule could earn from the
same skills (docs/model.md, "Composition read-outs"). --csv writes one row per life and
variant. This is an exploration on fixed elites: a variant that evolution ran under would
select other elites.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

from tdcbim.config import Config, ConfigError, read_yaml_file
from tdcbim.experiments.composition import composition_seeds, map_steps
from tdcbim.experiments.elites import elite
from tdcbim.model.life import live_alone, live_readout
from tdcbim.model.world import World

CONDITIONS = ("reinforcers", "experts")
ADULT_KEYS = (
    "learning.adult_selector",
    "learning.selector_actor_lr_adult",
    "learning.selector_critic_lr_adult",
    "learning.expert_noise_adult",
    "life.adult_steps",
    "life.trial_timeout",
)
MEASURES = ("fitness", "gain", "first", "last", "last_gain", "frozen", "greedy", "greedy_gain")
COLUMNS = ["condition", "run", "variant", "best_single", *MEASURES]


def parse_variant(text: str) -> dict[str, str]:
    """'section.key=value;...' -> {section.key: value}, each key one of ADULT_KEYS."""
    out = {}
    for item in filter(None, (part.strip() for part in text.split(";"))):
        key, sep, value = item.partition("=")
        if not sep or key.strip() not in ADULT_KEYS:
            raise argparse.ArgumentTypeError(f"{item!r}: a variant sets KEY=VALUE, KEY one of {', '.join(ADULT_KEYS)}")
        out[key.strip()] = value.strip()
    if not out:
        raise argparse.ArgumentTypeError("an empty variant")
    return out


def variant_config(base: dict, changes: dict[str, str]) -> Config:
    """The base config's sections with `changes` applied, validated by the schema."""
    data = {section: dict(values) for section, values in base.items()}
    for key, value in changes.items():
        section, name = key.split(".")
        data.setdefault(section, {})[name] = value  # text: the schema reads numbers from it, or names the key
    return Config.from_dict(data)


def window(result, cfg: Config, rates, index: int) -> float:
    """Mean over sub-tasks of the normalised rewards in record window `index` of the adult
    phase (-1: the last, which may be shorter)."""
    w, steps = cfg.life.window, cfg.life.adult_steps
    out = []
    for rec, rate in zip(result.adult, rates, strict=True):
        i = index % len(rec.rewards)
        out.append(rec.rewards[i] / (rate * (min(steps, w * (i + 1)) - w * i)))
    return float(np.mean(out))


def explore(folder: Path, variants: list[dict[str, str]], conditions=CONDITIONS, progress=sys.stderr) -> list[dict]:
    """One row per (condition, run, variant) of the module docstring; variant "" is the
    published adult phase."""
    base_path = folder / "config" / "compose.yaml"
    base = read_yaml_file(base_path)
    cfg = Config.from_file(base_path)
    configs = [("", cfg)] + [(";".join(f"{k}={v}" for k, v in ch.items()), variant_config(base, ch)) for ch in variants]

    rows = []
    for condition in conditions:
        for log in sorted((folder / "evolution" / condition).glob("run*.mcap"), key=lambda p: int(p.stem[3:])):
            run = int(log.stem[3:])
            genome = elite(log, cfg, condition, run)[0]
            seed = composition_seeds(cfg, condition, run)[0]
            best = max(a.fitness for a in live_alone(condition, genome, seed, cfg)[1])
            for name, c in configs:
                result, (frozen, greedy) = live_readout(condition, genome, seed, c, map_steps(c))
                rates = World.build(c).rates
                first, last = window(result, c, rates, 0), window(result, c, rates, -1)
                rows.append(
                    dict(condition=condition, run=run, variant=name, fitness=result.fitness, best_single=best,
                         gain=result.fitness / best, first=first, last=last, last_gain=last / best,
                         frozen=frozen.mean(), greedy=greedy.mean(), greedy_gain=greedy.mean() / best)
                )  # fmt: skip
            if progress:
                print(f"{condition} run {run}: done", file=progress)
    return rows


def table(rows: list[dict]) -> str:
    """Markdown: per condition and variant, the mean over runs of each measure."""
    lines = ["| condition | variant | runs | " + " | ".join(MEASURES) + " |", "|---|---|---|" + "---|" * len(MEASURES)]
    keys = list(dict.fromkeys((r["condition"], r["variant"]) for r in rows))
    for condition, variant in keys:
        sub = [r for r in rows if (r["condition"], r["variant"]) == (condition, variant)]
        cells = [f"{np.mean([r[m] for r in sub]):.{2 if 'gain' in m else 3}f}" for m in MEASURES]
        lines.append(f"| {condition} | {variant or 'as published'} | {len(sub)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, help="a published run (docs/results/paper) or a run's results/ folder")
    parser.add_argument("--variant", action="append", type=parse_variant, default=[], help="KEY=VALUE;... (repeat)")
    parser.add_argument("--condition", action="append", choices=CONDITIONS, help="default: both")
    parser.add_argument("--csv", type=Path, help="also write one row per life and variant")
    args = parser.parse_args(argv)
    try:
        rows = explore(args.folder, args.variant, tuple(args.condition or CONDITIONS))
    except (ConfigError, OSError) as exc:
        print(f"adult_selector: {exc}", file=sys.stderr)
        return 2
    print(table(rows))
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            writer = csv.DictWriter(f, COLUMNS)
            writer.writeheader()
            writer.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
