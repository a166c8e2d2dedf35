"""The numbers of a log that follow from its other numbers and its config through the
model, short of living a life. `tdcbim audit` checks them on every log that passes the
rest of the audit; each problem is one line naming the message and the field, as
data/substance.py words its own.

    evolve   every generation's genomes, rebuilt from the config's seeds and the logged
             fitnesses (evolution.first_generation, then next_generation): each
             generation's `parent` list, each /evolution/best genome (its individual's,
             rebuilt) and the re-evaluated genome, bit for bit
    learn    each window's performance is its rewards / (the oracle's rate of its
             sub-task x the window's steps), as learning_tests.run_test divides, bit for
             bit (the rates: model.oracle.reward_rates of the log's own config)

Logs made before the simulation was portable (`portable` is False: revisions before
PORTABLE, the commit that gave the model its own elementary functions and normals) drew
their mutations with NumPy's `rng.normal(0, mutation_sd)` (a ziggurat) and their oracle
with the C library's functions. Their genomes are rebuilt so, as the code of their
revision did (`legacy` mutations); their curves are checked against today's oracle,
whose rates are the same numbers for every published config (a trial's length in steps).
"""

from __future__ import annotations

import functools
import subprocess
from pathlib import Path

import numpy as np

from tdcbim.config import Config
from tdcbim.data.logs import Message
from tdcbim.data.substance import as_bits, first_other, window_steps
from tdcbim.experiments import evolution as ga
from tdcbim.experiments.seeds import genes_rng
from tdcbim.model.oracle import reward_rates

# The commit that put the model on its own elementary functions and Box-Muller normals
# (docs/checks.md, Same numbers everywhere): the logs of earlier revisions were made with
# the C library's functions and NumPy's normals, and a life re-lived here differs from theirs.
PORTABLE = "3e9a4abbc7da78ee6c5b7e9857b217d2d2757a4b"
# The revisions of every log published under docs/results/ (all of them before PORTABLE;
# docs/results/ is never rewritten), known without git
PUBLISHED_BEFORE = frozenset(
    {
        "0783e6e5bc6d6fc8a7d38a3676793c36be9ab143",
        "14e3bd1272c1d32ef26b9ad004aefcfe5026aa76",
        "1f09099a6fbda19b846188ea48410af6a3aa7b0e",
        "242742fe70a1947e35a3c30544b399b5873ee91a",
        "6cf04d9955677dfc46ff6652c119ea6e371d46a3",
        "7ae8be429a4918f14bdcfd62978ab75115d2adac",
        "9015248c8a40cbbc18683ee2d8700b635fd8e88b",
        "925cb1aa918550400ddeb46e2eab317bd07f5b00",
        "abd7c91487e2a4c82f46643c53ea13f1658ca22f",
        "b43d5ab884b6369b5de63579de3c499903cea7ec",
        "bc42bc4cb4b242638ed74c28d5ea0ccc62139965",
        "bf7b89c679d8d279de41058700c1c7758adc7994",
    }
)


def revision(meta: dict[str, str]) -> str:
    """The git revision a log's metadata names, less `+dirty`."""
    return meta.get("git_revision", "unknown").split("+")[0]


def portable(meta: dict[str, str]) -> bool:
    """Whether a log was made by the portable simulation (PORTABLE or a later revision):
    False for the published revisions and, where git knows the revision, for one before
    PORTABLE; True otherwise (a revision git does not know is taken at its word)."""
    rev = revision(meta)
    return rev not in PUBLISHED_BEFORE and _after_portable(rev) is not False


@functools.lru_cache(maxsize=64)
def _after_portable(rev: str) -> bool | None:
    """Whether git says PORTABLE is an ancestor of `rev` (or is it); None where it cannot say."""
    if rev == PORTABLE:
        return True
    try:
        ran = subprocess.run(
            ["git", "merge-base", "--is-ancestor", PORTABLE, rev],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return {0: True, 1: False}.get(ran.returncode)


def _where(topic: str, k: int, t: int) -> str:
    return f"{topic} message {k} (log time {t})"


def populations(cfg: Config, condition: str, run: int, generations: list[dict], legacy: bool = False):
    """Each generation's genomes and parents, rebuilt from the config's seeds and the
    logged fitnesses of the generations before (`generations`: the /evolution/generation
    payloads, in order): [(genomes (P, genes), parent (P,))], one more than the fitnesses
    allow where the last generation's offspring follow. `legacy`: the mutations as the
    code before PORTABLE drew them."""
    pop, parent = ga.first_generation(cfg, condition, run), np.full(cfg.evolution.population, -1)
    out = [(pop, parent)]
    for g, payload in enumerate(generations[:-1]):
        fitness = np.asarray(payload["fitness"], dtype=np.float64)
        pop, parent = (_legacy_next if legacy else ga.next_generation)(cfg, condition, run, g, pop, fitness)
        out.append((pop, parent))
    return out


def _legacy_next(cfg: Config, condition: str, run: int, generation: int, population: np.ndarray, fitness):
    """evolution.next_generation as the code before PORTABLE ran it: NumPy's normals."""
    ev = cfg.evolution
    rng = genes_rng(cfg, condition, run, generation + 1)
    parent_of = np.repeat(ga.rank(fitness)[: ev.parents], ev.population // ev.parents)
    children = population[parent_of].copy()
    mutate = rng.random(children.shape) < ga.gene_mutation_probability(cfg, children.shape[1])
    children += mutate * rng.normal(0.0, ev.mutation_sd, children.shape)
    keep = np.flatnonzero(np.arange(ev.population) % (ev.population // ev.parents) == 0)[: ev.elites]
    children[keep] = population[parent_of[keep]]
    return children, parent_of


def _by_topic(messages: list[Message]) -> dict[str, list[tuple[int, dict]]]:
    out: dict[str, list[tuple[int, dict]]] = {}
    for m in messages:
        out.setdefault(m.topic, []).append((m.log_time, m.payload))
    return out


def check_evolution(cfg: Config, meta: dict[str, str], messages: list[Message]) -> list[str]:
    """The problems of an evolution log's genomes and parents (module docstring)."""
    topics = _by_topic(messages)
    gens = topics.get("/evolution/generation", [])
    if not gens or len(gens) != cfg.evolution.generations:
        return []  # data/contents.py names a log of another length
    rebuilt = populations(cfg, meta["condition"], int(meta["run"]), [g for _, g in gens], not portable(meta))
    how = "rebuilt from the config's seeds and the logged fitnesses"
    problems = []
    for k, ((t, g), (_, parent)) in enumerate(zip(gens, rebuilt, strict=True)):
        at = first_other(g["parent"], parent.tolist())
        if at is not None and k > 0:
            problems.append(
                f"{_where('/evolution/generation', k, t)}: parent[{at}] is {g['parent'][at]!r}, its parents "
                f"{how} give {int(parent[at])} (the best of generation {k - 1}, ties: the lower index)"
            )
            break
    for k, (t, b) in enumerate(topics.get("/evolution/best", [])):
        gen, i = b["generation"], b["individual"]
        if not (0 <= gen < len(rebuilt) and 0 <= i < len(rebuilt[gen][0])):
            continue  # data/substance.py names a best of no generation or individual
        if (at := first_other(b["genome"], rebuilt[gen][0][i].tolist())) is not None:
            held = b["genome"][at] if at < len(b["genome"]) else "missing"
            problems.append(
                f"{_where('/evolution/best', k, t)}: genome[{at}] is {held!r}, the genome of generation {gen}'s "
                f"individual {i} {how} is {float(rebuilt[gen][0][i][at])!r}"
            )
            break
    for k, (t, r) in enumerate(topics.get("/evolution/reevaluation", [])):
        gen, i = r["generation"], r["individual"]
        if 0 <= gen < len(rebuilt) and 0 <= i < len(rebuilt[gen][0]):
            if (at := first_other(r["genome"], rebuilt[gen][0][i].tolist())) is not None:
                held = r["genome"][at] if at < len(r["genome"]) else "missing"
                problems.append(
                    f"{_where('/evolution/reevaluation', k, t)}: genome[{at}] is {held!r}, the genome of "
                    f"generation {gen}'s individual {i} {how} is {float(rebuilt[gen][0][i][at])!r}"
                )
    return problems


def curve_performance(rates, payload: dict) -> np.ndarray:
    """A /learning/curve's performance as learning_tests.run_test computes it from its rewards."""
    rewards = np.asarray(payload["rewards"], dtype=np.float64)
    sizes = window_steps(payload["steps"], payload["window"], len(rewards))
    return rewards / (rates[payload["task"] - 1] * sizes)


def check_curves(cfg: Config, messages: list[Message]) -> list[str]:
    """The problems of a learning log's curves (module docstring): the first window of
    each of at most one curve whose performance is not its rewards over the oracle's."""
    curves = [(m.log_time, m.payload) for m in messages if m.topic == "/learning/curve"]
    if not curves:
        return []
    rates = reward_rates(cfg)
    bad = []
    for k, (t, c) in enumerate(curves):
        if len(c["performance"]) != len(c["rewards"]):
            continue  # data/substance.py names it
        want = curve_performance(rates, c)
        differ = np.flatnonzero(as_bits(c["performance"]) != want.view(np.uint64))
        if len(differ):
            w = int(differ[0])
            bad.append(
                f"{_where('/learning/curve', k, t)}: performance[{w}] is {c['performance'][w]!r}, its rewards[{w}] "
                f"{c['rewards'][w]!r} over the oracle's {rates[c['task'] - 1]!r} rewards per step on sub-task "
                f"{c['task']} in {int(window_steps(c['steps'], c['window'], len(c['rewards']))[w])} steps give "
                f"{float(want[w])!r}"
            )
    return [bad[0] + (f" (and {len(bad) - 1} more curves)" if len(bad) > 1 else "")] if bad else []


def check_log(cfg: Config, meta: dict[str, str], messages: list[Message]) -> list[str]:
    """The problems of one log that passed provenance.read_log (its own config `cfg`,
    its run metadata and messages): the module docstring's checks of its kind."""
    if meta.get("kind") == "evolve":
        return check_evolution(cfg, meta, messages)
    if meta.get("kind") == "learn":
        return check_curves(cfg, messages)
    return []
