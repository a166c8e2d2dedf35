"""Composition read-outs: does a final elite's hierarchy beat its best expert alone?

For each re-evaluation seed of a run's final elite (evolution.reevaluation_seeds, so the
hierarchy's life is the re-evaluation's, bit for bit), one childhood, then the adult
phase E + 1 times (model.life.live_alone):
    hierarchy   as `live` runs it (the selector learns, or the evolved selector acts)
    expert j    expert j acts every step: the selector neither picks nor learns; its
                weights and the exploration noise are drawn as for the hierarchy
then, on every sub-task, each colour map: a fixed selector that gives each colour in view
(red, green, blue, and black: no track in view) to one expert, E^4 maps in all, each for
map_steps(cfg) steps on the sub-task's own stream. The best map per sub-task is what a
selector could earn from these skills by a fixed colour rule alone, with no learning
time: the composition read-outs' reference (RECON: the family of maps, its weights below).
The oracle's single-follower table of the layout (followers_table) says which sub-tasks
need composing at all: those no single follower (one colour, one hand) reaches.
"""

from __future__ import annotations

import numpy as np

from tdcbim.config import Config
from tdcbim.constants import CHANNELS, N_INPUTS, N_PIXELS
from tdcbim.experiments.evolution import reevaluation_seeds
from tdcbim.experiments.plan import colour_maps, map_steps
from tdcbim.model import kernel
from tdcbim.model.arena import Floor
from tdcbim.model.life import World, live_alone
from tdcbim.model.oracle import CODE, reward_rates, trial

HANDS = (1, -1)  # left-handed, right-handed (oracle.follow)
TIMED_OUT = -1  # a follower's steps where it does not reach the target
MAP_GAIN = 300.0  # a colour map's weight on a colour's inputs: one sample in view (1/9 of a cell) decides
MAP_BIAS = 15.0  # its bias: with no track colour in view, the expert given black acts


def composition_seeds(cfg: Config, condition: str, run: int) -> list[int]:
    """The seeds of a run's composition lives: its elite's re-evaluation seeds."""
    return reevaluation_seeds(cfg, condition, run)


def map_selector(mapping, n_experts: int) -> np.ndarray:
    """Selector weights (E, N_INPUTS) that carry out a colour map. A camera cell's inputs
    are its red, green and blue fractions; expert j's unit weighs each colour's inputs
    +MAP_GAIN if the map gives that colour to j, else -MAP_GAIN, and its bias is +MAP_BIAS
    if j has black, else -MAP_BIAS. So the colour that fills most of the view gives its
    expert a sigmoid of ~1 and every other ~0; with no colour in view, the bias decides."""
    W = np.full((n_experts, N_INPUTS), -MAP_GAIN)
    for c in range(CHANNELS):
        W[mapping[c], c:N_PIXELS:CHANNELS] = MAP_GAIN
    W[:, N_PIXELS] = -MAP_BIAS
    W[mapping[CHANNELS], N_PIXELS] = MAP_BIAS
    return W


def life_payload(cfg: Config, condition: str, genome, run: int, rep: int) -> dict:
    """The /composition/life message of re-evaluation life `rep` of a run's elite."""
    seed = composition_seeds(cfg, condition, run)[rep]
    E = cfg.life.n_experts
    maps = colour_maps(E)
    whole, alone, fixed = live_alone(condition, genome, seed, cfg, [map_selector(m, E) for m in maps], map_steps(cfg))
    best = fixed.argmax(axis=0)  # per sub-task, the first best map
    return {
        "condition": condition,
        "run": run,
        "rep": rep,
        "seed": seed,
        "fitness": whole.fitness,
        "performance": whole.performance.tolist(),
        "alone_fitness": [a.fitness for a in alone],
        "alone_performance": [a.performance.tolist() for a in alone],
        "map_performance": [float(fixed[i, k]) for k, i in enumerate(best)],
        "maps": [list(maps[i]) for i in best],
    }


def followers_table(cfg: Config) -> dict:
    """The /composition/followers message: per sub-task its colour sequence, the oracle's
    best trial length (as `tdcbim oracle` prints it) and each single follower's (colour
    R, G, B x hand left, right; TIMED_OUT where it does not reach the target). The
    followers see through the kernel's camera (the same inputs, ~1000x faster)."""
    tasks = Floor(cfg.arena).subtasks()
    see = kernel_camera(cfg)
    steps = [[[_steps(trial(cfg, task, hand, colour, see)) for hand in HANDS] for colour in CODE] for task in tasks]
    return {
        "sequences": [t.colours for t in tasks],
        "oracle_steps": [round(1 / rate) for rate in reward_rates(cfg)],
        "steps": steps,
    }


def kernel_camera(cfg: Config):
    """pose -> the camera inputs (a new array), computed by the kernel's camera."""
    world = World.build(cfg)

    def see(pose):
        x = np.empty(N_INPUTS)
        kernel.see(world.geo, np.asarray(pose, dtype=np.float64), x)
        return x

    return see


def _steps(t) -> int:
    return TIMED_OUT if t.steps is None else t.steps
