"""Typed, frozen configuration of the model and of one life.

Every field carries, in its metadata, a one-line meaning with its unit, whether the value
is stated by the paper (FACT) or is our reconstruction (RECON), and the allowed range.
`Config.from_dict` builds the whole tree from a (YAML-loaded) mapping, refusing unknown
keys and out-of-range values with a message that names the key and the allowed range.
`schema()` derives a JSON Schema from the same fields, so the docs, the validation and
the workflow's schema never disagree. `parse_yaml` is how tdcbim reads YAML, here and
everywhere else: safe, and refusing with a ConfigError a key given twice in one mapping
(not the last one silently winning), nesting past Python's recursion limit, a value
its tag cannot make (a 5000-digit integer, February 30), and aliases past a small budget
(more than MAX_ALIASES of them, or more than MAX_EXPANDED values once expanded: an alias
bomb of 429 bytes names 10^9 values). `read_yaml_file` reads a config file so, and
refuses YTE templating (`__use_yte__`, which Snakemake would run as Python). A message
shows a value as `excerpt` gives it: at most EXCERPT characters, whatever its size.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import re
import reprlib
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, get_type_hints

import yaml

from tdcbim.constants import ADULT_SELECTORS, CREDITS, SIGNALS


class ConfigError(ValueError):
    """A config value or key that is not allowed; the message names the key."""


EXCERPT = 80  # the most characters of a value that a message shows (excerpt)
_SHORT = reprlib.Repr()
_SHORT.maxlevel, _SHORT.maxstring, _SHORT.maxother, _SHORT.maxlong = 3, EXCERPT, EXCERPT, EXCERPT


def excerpt(value, limit: int = EXCERPT) -> str:
    """repr(value) if it is at most `limit` characters, else its beginning and "...": made
    from a bounded walk of the value (reprlib's) when the value is large, so that a value
    of 10^9 shared leaves is shown in microseconds."""
    try:
        text = repr(value) if _small(value) else _SHORT.repr(value)
    except Exception:  # a repr that fails (an integer past Python's digit limit)
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _small(value, most: int = 256) -> bool:
    """Whether `value` holds at most `most` items and strings, all short (a bounded walk)."""
    todo, seen = [value], 0
    while todo:
        item = todo.pop()
        seen += 1
        if seen > most or (isinstance(item, (str, bytes)) and len(item) > EXCERPT):
            return False
        if isinstance(item, dict):
            todo += [*item.keys(), *item.values()]
        elif isinstance(item, (list, tuple, set, frozenset)):
            todo += list(item)
    return True


LAYOUTS = ("rings", "junctions")  # the sub-task layouts of arena.layout (arena.py draws each)


def _f(default, doc: str, tag: str, lo=None, hi=None, choices=None, added=False):
    """A dataclass field with its documentation and allowed range in the metadata.

    added: an option added after the published runs. While it holds its default it is
    left out of the config as a mapping (to_dict: the logs' config, their fingerprints),
    so that the logs of a run that does not use it stay what they were. So its default
    never changes: a config file sets another value (config/config.yaml sets arena.layout).
    """
    meta = {"doc": doc, "tag": tag, "min": lo, "max": hi, "choices": choices, "added": added}
    return field(default=default, metadata=meta)


@dataclass(frozen=True)
class ArenaConfig:
    """The walled square arena and its floor (see arena.py)."""

    side: float = _f(1.0, "side of the square arena (m)", "RECON", 0.2, 10.0)
    wall_margin: float = _f(0.02, "closest the robot centre gets to a wall (m)", "RECON", 0.0, 0.2)
    hex_side: float = _f(0.14, "side of each hexagon of the floor flower (m)", "RECON", 0.02, 0.3)
    line_width: float = _f(0.035, "width of a coloured hexagon side (m)", "RECON", 0.005, 0.1)
    raster: int = _f(1024, "floor raster resolution (pixels per side)", "RECON", 64, 4096)
    target_radius: float = _f(0.04, "radius of an adult target disk (m)", "RECON", 0.005, 0.2)
    layout: str = _f(
        "rings",
        "the six adult sub-tasks on the flower: junctions (each needs a switch of follower at a junction; "
        "config/config.yaml's) or rings (the first layout; one colour follower solves 1-4)",
        "RECON",
        choices=LAYOUTS,
        added=True,
    )


@dataclass(frozen=True)
class RobotConfig:
    """Kinematics of the two-wheel robot."""

    max_translation: float = _f(0.01, "translation at a0 = 1 (m per step)", "RECON", 1e-4, 0.1)
    speed_floor: float = _f(0.5, "translation at a0 = 0, as a fraction of the maximum", "RECON", 0.0, 1.0)
    max_rotation_deg: float = _f(30.0, "rotation at a1 = 0 or 1 (degrees per step)", "RECON", 1.0, 180.0)


@dataclass(frozen=True)
class CameraConfig:
    """The 2 x 6 floor camera."""

    cell: float = _f(0.02, "side of one of the 2 x 6 camera cells (m)", "RECON", 0.002, 0.1)
    offset: float = _f(0.02, "distance from robot centre to the near row (m)", "RECON", 0.0, 0.2)
    samples: int = _f(3, "floor samples per cell side (samples x samples per cell)", "RECON", 1, 8)


@dataclass(frozen=True)
class LearningConfig:
    """Learning rates, noise and discount of the experts, the selector and the flat learner."""

    gamma: float = _f(0.95, "discount factor of every critic", "RECON", 0.0, 0.999)
    expert_critic_lr: float = _f(0.02, "expert critic learning rate", "RECON", 0.0, 10.0)
    expert_actor_lr: float = _f(0.02, "expert actor learning rate", "RECON", 0.0, 10.0)
    expert_noise_child: float = _f(0.2, "sd of the Gaussian exploration of experts in childhood", "RECON", 0.0, 2.0)
    expert_noise_adult: float = _f(0.0, "sd of the Gaussian exploration of experts in adulthood", "RECON", 0.0, 2.0)
    selector_critic_lr: float = _f(0.02, "selector critic learning rate", "RECON", 0.0, 10.0)
    selector_actor_lr_child: float = _f(0.1, "selector actor learning rate in childhood", "RECON", 0.0, 10.0)
    selector_actor_lr_adult: float = _f(1.0, "selector actor learning rate in adulthood", "RECON", 0.0, 10.0)
    selector_critic_lr_adult: float = _f(0.02, "selector critic learning rate in adulthood", "RECON", 0.0, 10.0)
    uniform_mix: float = _f(0.1, "share of a uniform pick mixed into the childhood selector", "RECON", 0.0, 1.0)
    selector_rule: str = _f(
        "onehot",
        "selector actor update: onehot (every unit moves towards the one-hot pick: the paper's delta "
        "rule) or picked (only the picked unit learns), in childhood and adulthood",
        "RECON",
        choices=("picked", "onehot"),
    )
    adult_selector: str = _f(
        "step",
        "adult selector: step (picks and learns every step, the paper's) or option (keeps its pick until the "
        "colour in view changes or the trial ends, and learns from the return since its decision; beyond the paper)",
        "RECON",
        choices=ADULT_SELECTORS,
        added=True,
    )
    init_weight: float = _f(0.1, "learners start with weights drawn from U[-w, w]", "RECON", 0.0, 1.0)
    flat_actor_lr: float = _f(0.02, "flat learner actor learning rate (0.02 = matched to experts)", "RECON", 0.0, 10.0)
    flat_critic_lr: float = _f(0.02, "flat learner critic learning rate", "RECON", 0.0, 10.0)
    flat_noise: float = _f(0.2, "sd of the flat learner's Gaussian exploration", "RECON", 0.0, 2.0)


@dataclass(frozen=True)
class LifeConfig:
    """One life: childhood, adult sub-tasks, records."""

    n_experts: int = _f(3, "number of experts (the paper uses 3)", "FACT", 1, 32)
    childhood_steps: int = _f(200_000, "length of childhood (steps)", "RECON", 0, 100_000_000)
    adult_steps: int = _f(20_000, "steps of adult learning per sub-task", "RECON", 1, 100_000_000)
    trial_timeout: int = _f(500, "steps before an adult trial is cut and restarted", "RECON", 1, 1_000_000)
    window: int = _f(1_000, "steps per record window (childhood and adulthood)", "RECON", 1, 10_000_000)
    childhood_signal: str = _f(
        "td",
        "selector reward in childhood: td (TD-CB-IM, eq. 3), abs_td, reward, random",
        "FACT",
        choices=SIGNALS,
    )
    reinforcer_credit: str = _f(
        "view",
        "an expert's childhood reward: view (its reinforcer's output for the camera image), distance (that "
        "output times the step's translation command as a share of top speed, so faster pays more) or evolved "
        "(1 - f + f x that share, f in [0, 1] one more gene of each reinforcer: evolution decides)",
        "RECON",
        choices=CREDITS,
        added=True,
    )


@dataclass(frozen=True)
class EvolutionConfig:
    """The genetic algorithm (one run)."""

    generations: int = _f(100, "generations of one GA run", "FACT", 1, 100_000)
    population: int = _f(20, "individuals per generation", "RECON", 2, 10_000)
    parents: int = _f(5, "best individuals that each get population / parents offspring", "RECON", 1, 10_000)
    elites: int = _f(1, "of those offspring, unmutated copies of the best parents", "RECON", 0, 10_000)
    mutation_rate: float = _f(0.1, "probability that a gene of an offspring is mutated", "RECON", 0.0, 1.0)
    mutated_genes: float = _f(
        0.0,
        "expected mutated genes per offspring, whatever the genome size (a gene mutates with probability "
        "this / genes, at most 1); 0: off, mutation_rate per gene",
        "RECON",
        0.0,
        100_000.0,
        added=True,
    )
    mutation_sd: float = _f(1.0, "sd of the Gaussian added to a mutated gene", "RECON", 0.0, 100.0)
    gene_range: float = _f(1.0, "genes of the first generation are drawn from U[-g, g]", "RECON", 0.0, 100.0)
    childhood_seeds: int = _f(2, "lives (childhood seeds) averaged into a reinforcers fitness", "RECON", 1, 100)
    reevaluations: int = _f(10, "fresh-seed lives re-evaluating the final elite of a run", "RECON", 1, 10_000)


@dataclass(frozen=True)
class LearningTestConfig:
    """Learning tests of Figure 3b: adult learning of the best individual of each run."""

    repeats: int = _f(10, "learning tests per run (each: the 6 sub-tasks, fresh seeds)", "FACT", 1, 10_000)
    steps: int = _f(1_000_000, "adult learning steps per sub-task in a learning test", "RECON", 1, 1_000_000_000)
    window: int = _f(10_000, "steps per performance window of a learning curve", "RECON", 1, 100_000_000)
    tuned_actor_lr: float = _f(0.5, "actor learning rate of the tuned flat learner", "RECON", 0.0, 10.0)
    tuned_critic_lr: float = _f(0.1, "critic learning rate of the tuned flat learner", "RECON", 0.0, 10.0)


@dataclass(frozen=True)
class TraceConfig:
    """Behaviour traces of Figure 4 (every step logged)."""

    childhood_steps: int = _f(3000, "steps traced at the start and at the end of childhood", "RECON", 1, 1_000_000)
    adult_steps: int = _f(600, "last steps of each adult sub-task traced, after learning", "RECON", 1, 1_000_000)
    mark_every: int = _f(10, "the selected expert is marked every this many steps in Figure 4", "FACT", 1, 10_000)


@dataclass(frozen=True)
class BestCurveConfig:
    """The best curve without the winner's curse: each generation's best genome lived again
    on fresh seeds (not in the paper)."""

    lives: int = _f(4, "fresh-seed lives re-evaluating each generation's best genome", "RECON", 1, 10_000, added=True)
    every: int = _f(
        1,
        "re-evaluate the best genome of every this many generations (0, k, 2k, ...; the last always)",
        "RECON",
        1,
        100_000,
        added=True,
    )


@dataclass(frozen=True)
class ExperimentConfig:
    """The experiment as a whole: root seed and number of GA runs."""

    seed: int = _f(2007, "root seed of the whole experiment", "RUN", 0, 2**63 - 1)
    runs: int = _f(10, "GA runs per condition", "FACT", 1, 10_000)


@dataclass(frozen=True)
class Config:
    """The whole configuration: model, one life, evolution and experiment."""

    arena: ArenaConfig = field(default_factory=ArenaConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    learning: LearningConfig = field(default_factory=LearningConfig)
    life: LifeConfig = field(default_factory=LifeConfig)
    evolution: EvolutionConfig = field(default_factory=EvolutionConfig)
    learning_test: LearningTestConfig = field(default_factory=LearningTestConfig)
    trace: TraceConfig = field(default_factory=TraceConfig)
    best_curve: BestCurveConfig = field(default_factory=BestCurveConfig)
    experiment: ExperimentConfig = field(default_factory=ExperimentConfig)

    def __post_init__(self):
        ev = self.evolution
        if ev.population % ev.parents:
            raise ConfigError(
                f"evolution.parents: {ev.parents} must divide evolution.population "
                f"({ev.population}) so that every parent gets the same number of offspring"
            )
        if ev.elites > ev.parents:
            raise ConfigError(
                f"evolution.elites: {ev.elites} is more than evolution.parents "
                f"({ev.parents}); allowed: 0 to {ev.parents}"
            )

    @classmethod
    def from_dict(cls, data: dict[str, Any] | None) -> Config:
        return _build(cls, data or {}, "")

    @classmethod
    def from_file(cls, path: str | Path) -> Config:
        data = read_yaml_file(path)
        if data is not None and not isinstance(data, dict):
            raise ConfigError(f"config file {path} must hold a mapping at its top level")
        return cls.from_dict(data)

    def check_experiment(self, stage: str = "report") -> Config:
        """The cross-key checks of the learning tests and traces, as far as `stage` reads
        them (the workflow runs all of them before any job; `tdcbim learn` and `trace`
        run their own)."""
        lt, tr, life = self.learning_test, self.trace, self.life
        if "learning_test" in STAGES[stage] and lt.window > lt.steps:
            raise ConfigError(f"learning_test.window: {lt.window} is more than learning_test.steps ({lt.steps})")
        if "trace" not in STAGES[stage]:
            return self
        if 2 * tr.childhood_steps > life.childhood_steps:
            raise ConfigError(
                f"trace.childhood_steps: {tr.childhood_steps} twice is more than life.childhood_steps "
                f"({life.childhood_steps}); allowed: up to {life.childhood_steps // 2}"
            )
        if tr.adult_steps > lt.steps:
            raise ConfigError(f"trace.adult_steps: {tr.adult_steps} is more than learning_test.steps ({lt.steps})")
        return self

    def replace(self, **sections) -> Config:
        """A copy with whole sections or `section__key=value` entries replaced."""
        out = {s.name: dataclasses.asdict(getattr(self, s.name)) for s in fields(self)}
        for key, value in sections.items():
            sec, _, name = key.partition("__")
            out[sec][name] = value
        return Config.from_dict(out)

    def to_dict(self) -> dict[str, Any]:
        """Every section as a mapping of its keys, less the added options at their default,
        and less a section added whole (best_curve) while all of it is at its default."""
        out = {}
        for s in fields(self):
            sec = getattr(self, s.name)
            keys = {
                f.name: getattr(sec, f.name)
                for f in fields(sec)
                if not (f.metadata["added"] and getattr(sec, f.name) == f.default)
            }
            if keys or not all(f.metadata["added"] for f in fields(sec)):
                out[s.name] = keys
        return out

    def stage_dict(self, stage: str) -> dict[str, Any]:
        """The sections a stage of the experiment reads (see STAGES), as a mapping."""
        if stage not in STAGES:
            raise ValueError(f"unknown stage {stage!r} (allowed: {', '.join(STAGES)})")
        full = self.to_dict()
        return {k: v for k, v in full.items() if k in STAGES[stage]}

    def fingerprint(self, stage: str) -> str:
        """The provenance fingerprint of a stage's logs: sha256 of the canonical JSON of
        the sections the stage reads, less what does not change one run's numbers
        (experiment.runs: how many runs there are)."""
        return fingerprint_of(self.stage_dict(stage))


def fingerprint_of(sections: dict[str, Any]) -> str:
    """sha256 (hex) of canonical JSON of typed config sections (see Config.fingerprint)."""
    text = json.dumps(_results_only(sections), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def _results_only(sections: dict[str, Any]) -> dict[str, Any]:
    """Config sections less experiment.runs, which changes no run's numbers."""
    data = {k: dict(v) if isinstance(v, dict) else v for k, v in sections.items()}
    if isinstance(data.get("experiment"), dict):
        data["experiment"].pop("runs", None)
    return data


def first_difference(mine: dict[str, Any], other: dict[str, Any], prefix: str = "") -> tuple[str, Any, Any] | None:
    """(dotted key, value in `mine`, value in `other`) of the first key where two config
    mappings differ (a key missing on one side: None there; experiment.runs does not
    count, as in the fingerprint), or None if they agree."""
    if not prefix:
        mine, other = _results_only(mine), _results_only(other)
    for key in sorted(set(mine) | set(other), key=str):
        a, b = mine.get(key), other.get(key)
        if isinstance(a, dict) and isinstance(b, dict):
            found = first_difference(a, b, f"{prefix}{key}.")
            if found:
                return found
        elif a != b:
            return f"{prefix}{key}", a, b
    return None


# Stage -> the sections it reads. Each stage's jobs see (and log, and are re-run by
# Snakemake for) only these sections, so that e.g. changing the learning tests does not
# re-run the evolution. A test checks that they are Config's sections, in its order.
# best_curve, added after the published runs, is read by the best curve's jobs
# (reevaluate) and by the audit and the claims table (report), which read their logs and
# table; while it is all at its default it is left out of the mapping (to_dict), so the
# report's config is what it was.
_MODEL = ("arena", "robot", "camera", "learning", "life")
STAGES = {
    "evolve": (*_MODEL, "evolution", "experiment"),
    "learn": (*_MODEL, "evolution", "learning_test", "experiment"),
    "trace": (*_MODEL, "evolution", "learning_test", "trace", "experiment"),
    "compose": (*_MODEL, "evolution", "experiment"),
    "reevaluate": (*_MODEL, "evolution", "best_curve", "experiment"),
    "adult": (*_MODEL, "evolution", "experiment"),  # the adult sweep (beyond the paper): its cells are plan.py's
    "report": (*_MODEL, "evolution", "learning_test", "trace", "best_curve", "experiment"),
}


_INT = re.compile(r"[+-]?\d+")
_FLOAT = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")


def number_from_text(value, typ):
    """A number written as text (Snakemake's --config passes nested values as strings)."""
    if isinstance(value, str):
        text = value.strip()
        if typ is int and _INT.fullmatch(text):
            return int(text)
        if typ is float and _FLOAT.fullmatch(text):
            return float(text)
    return value


def _check_value(key: str, value, typ, meta) -> Any:
    value = number_from_text(value, typ)
    if typ is bool or typ == "bool":
        if not isinstance(value, bool):
            raise ConfigError(f"{key}: expected true or false, got {excerpt(value)}")
        return value
    if typ is int or typ == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{key}: expected an integer in {_range(meta)}, got {excerpt(value)}")
    elif typ is float or typ == "float":
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ConfigError(f"{key}: expected a number in {_range(meta)}, got {excerpt(value)}")
        value = float(value)
    elif typ is str or typ == "str":
        if meta.get("choices") and value not in meta["choices"]:
            allowed = ", ".join(meta["choices"])
            raise ConfigError(f"{key}: expected one of {allowed}, got {excerpt(value)}")
        return value
    lo, hi = meta.get("min"), meta.get("max")
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise ConfigError(f"{key}: {excerpt(value)} is outside the allowed range {_range(meta)}")
    return value


# The aliases a YAML document may hold (`*name`, a second mention of an anchored value),
# and the values it may name once they are expanded. A config needs none (the project's
# hold none); a bomb of 429 bytes (9 anchors, each a list of ten aliases of the one
# before) names 10^9 values, and even an error message walking them takes minutes.
MAX_ALIASES = 100
MAX_EXPANDED = 100_000


class _AliasBudget(yaml.YAMLError):
    """A document whose aliases are past the budget (MAX_ALIASES, MAX_EXPANDED)."""


class _UniqueKeyLoader(yaml.SafeLoader):
    """yaml.SafeLoader that refuses a key given twice in one mapping (merge keys aside),
    and aliases past the budget: more than MAX_ALIASES, or a document they expand past
    MAX_EXPANDED values (each counted as often as it is named). Both are refused once the
    document is composed (its nodes, which name each aliased value once), before one
    value is made."""

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            self._aliases = getattr(self, "_aliases", 0) + 1
            if self._aliases > MAX_ALIASES:
                mark = self.peek_event().start_mark
                raise _AliasBudget(f"holds more than {MAX_ALIASES} YAML aliases (*name) at line {mark.line + 1}")
        return super().compose_node(parent, index)

    def get_single_node(self):
        node = super().get_single_node()
        if node is not None and getattr(self, "_aliases", 0):
            _expanded(node, {}, set())
        return node

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue
                key = self.construct_object(key_node, deep=True)
                try:
                    twice = key in seen
                    seen.add(key)
                except TypeError:  # an unhashable key: the base class refuses it
                    continue
                if twice:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"the key {key!r} is given twice", key_node.start_mark
                    )
        return super().construct_mapping(node, deep)


def _expanded(node, sizes: dict[int, int], open_: set[int]) -> int:
    """The values `node` names once its aliases are expanded (memoised by node: the walk
    sees each node once); _AliasBudget past MAX_EXPANDED or for a value that holds itself."""
    key = id(node)
    if key in sizes:
        return sizes[key]
    if key in open_:
        raise _AliasBudget("holds a YAML alias inside the value it names (a value that holds itself)")
    open_.add(key)
    if isinstance(node, yaml.SequenceNode):
        size = 1 + sum(_expanded(item, sizes, open_) for item in node.value)
    elif isinstance(node, yaml.MappingNode):
        size = 1 + sum(_expanded(k, sizes, open_) + _expanded(v, sizes, open_) for k, v in node.value)
    else:
        size = 1
    open_.discard(key)
    if size > MAX_EXPANDED:
        raise _AliasBudget(f"holds YAML aliases that expand it past {MAX_EXPANDED:,} values (an alias bomb)")
    sizes[key] = size
    return size


def check_expanded(data: Any, what: str) -> None:
    """Refuse (ConfigError naming `what`) a loaded config that names more than MAX_EXPANDED
    values, each counted as often as it is named: what another YAML loader made of an
    alias bomb (Snakemake's, of --config and --configfile), whose lists share one another.
    The walk sees each list and mapping once, so a bomb is refused in microseconds."""
    sizes: dict[int, int] = {}

    def walk(value, open_: set[int]) -> int:
        if not isinstance(value, (dict, list, tuple)):
            return 1
        key = id(value)
        if key in sizes:
            return sizes[key]
        if key in open_:
            raise ConfigError(f"{what} holds a value inside itself")
        open_.add(key)
        items = [*value.keys(), *value.values()] if isinstance(value, dict) else value
        size = 1 + sum(walk(item, open_) for item in items)
        open_.discard(key)
        if size > MAX_EXPANDED:
            raise ConfigError(f"{what} names more than {MAX_EXPANDED:,} values (YAML aliases expanded: an alias bomb)")
        sizes[key] = size
        return size

    try:
        walk(data, set())
    except RecursionError:
        raise ConfigError(f"{what} is nested too deeply (past Python's recursion limit) to be a config") from None


def parse_yaml(text: str | bytes, what: str) -> Any:
    """YAML text as tdcbim reads it (see the module docstring); ConfigError naming `what`."""
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)  # a SafeLoader
    except _AliasBudget as exc:
        raise ConfigError(f"{what} {exc}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{what} is not valid YAML: {_yaml_reason(exc)}") from None
    except RecursionError:
        raise ConfigError(f"{what} is nested too deeply (past Python's recursion limit) to be a config") from None
    except (ValueError, OverflowError) as exc:  # a value its tag cannot make: a 5000-digit int, February 30
        raise ConfigError(f"{what} is not valid YAML: {exc}") from None


def read_yaml_file(path: str | Path) -> Any:
    """A YAML config file, read by parse_yaml; not one that asks for YTE templating."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file not found: {path}")
    try:
        text = path.read_text()
    except UnicodeDecodeError:
        raise ConfigError(f"config file {path} is not text (not UTF-8); expected YAML") from None
    except OSError as exc:
        raise ConfigError(f"config file {path} cannot be read: {exc.strerror or exc}") from None
    data = parse_yaml(text, f"config file {path}")
    if isinstance(data, dict) and "__use_yte__" in data:
        raise ConfigError(
            f"config file {path}: __use_yte__ asks for YTE templating, which runs the Python the file holds; "
            "a config is plain YAML"
        )
    return data


def _yaml_reason(exc) -> str:
    """A YAML error in one line: what is wrong and where."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    return f"{problem}{where}"


def _range(meta) -> str:
    return f"[{meta.get('min')}, {meta.get('max')}]"


def _build(cls, data: dict, prefix: str):
    if not isinstance(data, dict):
        raise ConfigError(f"{prefix.rstrip('.') or 'config'}: expected a mapping, got {excerpt(data)}")
    hints = get_type_hints(cls)
    known = {f.name: f for f in fields(cls)}
    for key in data:
        if key not in known:
            allowed = ", ".join(known)
            name = key if isinstance(key, str) and len(key) <= EXCERPT else excerpt(key)
            raise ConfigError(f"{prefix}{name}: unknown key (allowed: {allowed})")
    kwargs = {}
    for name, f in known.items():
        if name not in data:
            continue
        typ = hints[name]
        if dataclasses.is_dataclass(typ):
            kwargs[name] = _build(typ, data[name], f"{prefix}{name}.")
        else:
            kwargs[name] = _check_value(f"{prefix}{name}", data[name], typ, f.metadata)
    return cls(**kwargs)


def schema(cls=Config) -> dict[str, Any]:
    """JSON Schema of a config class, built from the field metadata."""
    hints = get_type_hints(cls)
    props = {}
    for f in fields(cls):
        typ = hints[f.name]
        if dataclasses.is_dataclass(typ):
            sub = schema(typ)
            sub["description"] = typ.__doc__.strip()
            sub["default"] = {}
            props[f.name] = sub
            continue
        m = f.metadata
        entry: dict[str, Any] = {
            "type": {int: "integer", float: "number", str: "string", bool: "boolean"}[typ],
            "description": f"{m['doc']} ({m['tag']})",
            "default": f.default,
        }
        if m.get("min") is not None:
            entry["minimum"] = m["min"]
        if m.get("max") is not None:
            entry["maximum"] = m["max"]
        if m.get("choices"):
            entry["enum"] = list(m["choices"])
        props[f.name] = entry
    return {"type": "object", "additionalProperties": False, "properties": props}


def schema_yaml() -> str:
    """The workflow's config schema (workflow/schemas/config.schema.yaml), as YAML text."""
    doc = {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "description": "tdcbim workflow config; generated by `tdcbim schema --yaml` from "
        "src/tdcbim/config.py (do not edit by hand: a test checks it)",
        **schema(),
    }
    return yaml.safe_dump(doc, sort_keys=False, width=100)


def config_markdown() -> str:
    """config/README.md, the workflow catalog's description of the config: every key of
    every section with its default, allowed values, tag and meaning (from the fields, as
    the schema is; a test keeps the file equal to it)."""
    lines = [
        "# Configuration",
        "",
        "<!-- generated by `tdcbim schema --markdown` from src/tdcbim/config.py; a test checks it -->",
        "",
        "The workflow reads `config/config.yaml` (the default scale); add `--configfile config/paper.yaml`",
        "for the paper's full protocol or `--configfile config/tiny.yaml` for a one-minute check, and",
        "`config/sweep.yaml` names the points of the RECON sweep (`snakemake --cores 2 sweep`). A config",
        "file holds any subset of the sections below; a key it leaves out takes the default given here,",
        "which is the paper's full protocol. Any key may also be set on the command line, e.g.",
        "`--config evolution='{generations: 10}'`. An unknown key or a value outside its allowed range",
        "stops the run before any job, with one line naming the key",
        "(`workflow/schemas/config.schema.yaml` holds the same rules as a JSON Schema).",
        "",
        "Tags: FACT (stated by the paper), RECON (our reconstruction, see docs/model.md), RUN (a",
        "setting of the run, not of the model).",
    ]
    hints = get_type_hints(Config)
    for section in fields(Config):
        cls = hints[section.name]
        lines += ["", f"## `{section.name}`", "", cls.__doc__.strip(), ""]
        lines += ["| key | default | allowed | tag | meaning |", "|---|---|---|---|---|"]
        for f in fields(cls):
            m = f.metadata
            allowed = " or ".join(f"`{c}`" for c in m["choices"]) if m.get("choices") else _range(m)
            lines.append(f"| `{section.name}.{f.name}` | {f.default} | {allowed} | {m['tag']} | {m['doc']} |")
    return "\n".join(lines) + "\n"


def recon_table(cls=Config, prefix: str = "") -> list[tuple[str, Any, str, str]]:
    """(key, default, tag, meaning) for every leaf field, for the docs."""
    rows = []
    hints = get_type_hints(cls)
    for f in fields(cls):
        typ = hints[f.name]
        if dataclasses.is_dataclass(typ):
            rows += recon_table(typ, f"{prefix}{f.name}.")
        else:
            rows.append((f"{prefix}{f.name}", f.default, f.metadata["tag"], f.metadata["doc"]))
    return rows
