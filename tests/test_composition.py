"""Composition read-outs (experiments/composition.py, `tdcbim composition`): each expert
alone against the hierarchy, on the elite's re-evaluation seeds."""

import numpy as np
import pandas as pd
import pytest

from helpers import run_cli
from tdcbim.analysis.claims import c1
from tdcbim.analysis.composition import estimates, follower_details, per_run, task_details, task_means
from tdcbim.config import Config
from tdcbim.data.composition import COMPOSITION_COLUMNS, FOLLOWER_COLUMNS
from tdcbim.data.logs import LogError, read_messages
from tdcbim.data.tables import build_table
from tdcbim.experiments.composition import HANDS, colour_maps, kernel_camera, map_selector, map_steps
from tdcbim.experiments.expected import expected
from tdcbim.experiments.jobs import compose
from tdcbim.model.arena import Floor
from tdcbim.model.life import live, live_alone, live_readout, run_subtask
from tdcbim.model.oracle import trial
from tdcbim.model.selector import probabilities


def test_forced_expert_acts_alone_and_the_default_is_unchanged(tiny_cfg):
    """live(forced_expert=j) picks expert j at every adult step; live_alone's hierarchy is
    `live` bit for bit, and its expert j is live(forced_expert=j)."""
    genome = np.random.default_rng(3).uniform(-1, 1, 3 * 37)
    whole, alone, fixed = live_alone("reinforcers", genome, 9, tiny_cfg)
    assert fixed.shape == (0, 6)
    plain = live("reinforcers", genome, 9, tiny_cfg)
    assert whole.fitness == plain.fitness and np.array_equal(whole.performance, plain.performance)
    for j in range(3):
        forced = live("reinforcers", genome, 9, tiny_cfg, forced_expert=j)
        assert forced.fitness == alone[j].fitness
        picks = np.sum([rec.picks.sum(axis=(0, 1)) for rec in forced.adult], axis=0)
        assert picks[j] == picks.sum() == 6 * tiny_cfg.life.adult_steps
    with pytest.raises(ValueError, match="forced_expert"):
        live("flat", None, 9, tiny_cfg, forced_expert=0)


def test_a_read_out_freezes_what_each_adult_selector_learned(tiny_cfg):
    """live_readout: its life is `live` bit for bit; per sub-task, its roulette read-out is
    the fixed selector of live_alone given the weights that sub-task ended with (run_subtask's
    `keep`, not the random ones it started from); the greedy one differs from it."""
    from tdcbim.experiments.composition import map_steps
    from tdcbim.model.life import _grow

    genome = np.random.default_rng(4).uniform(-1, 1, 3 * 37)
    steps = map_steps(tiny_cfg)
    whole, out = live_readout("reinforcers", genome, 9, tiny_cfg, steps)
    plain = live("reinforcers", genome, 9, tiny_cfg)
    assert out.shape == (2, 6) and whole.fitness == plain.fitness
    assert np.array_equal(whole.performance, plain.performance)
    young = _grow("reinforcers", genome, 9, tiny_cfg)
    kept = []
    for k in range(6):
        rng = np.random.default_rng(young.streams[k])
        first = np.random.default_rng(young.streams[k]).uniform(-0.1, 0.1, (3, 37))
        kept.append(np.empty((3, 37)))
        run_subtask(young.world, young.brain, k, rng, tiny_cfg.life.adult_steps, keep=kept[-1])
        assert not np.allclose(kept[-1], first)
    _, _, fixed = live_alone("reinforcers", genome, 9, tiny_cfg, kept, steps)
    assert np.array_equal(np.diag(fixed), out[0])
    assert not np.array_equal(out[0], out[1])
    with pytest.raises(ValueError, match="read-out"):
        live_readout("experts_selector", np.zeros(1), 9, tiny_cfg, steps)


@pytest.mark.parametrize("condition", ["experts", "experts_selector"])
def test_composition_log_table_and_command(tiny_log, tiny_cfg, tiny_file, tmp_path, condition):
    """The log's hierarchy is the evolution log's re-evaluation, seed for seed; the table
    has one row per life and actor; its contents match the config; the command refuses
    another run's evolution log."""
    evo = tiny_log(condition, 0)
    out = compose(tiny_cfg, condition, 0, tmp_path / "c.mcap", evo, progress=None)
    (reeval,) = [m.payload for m in read_messages(evo, ["/evolution/reevaluation"])]
    lives = [m.payload for m in read_messages(out, ["/composition/life"])]
    assert [p["seed"] for p in lives] == reeval["seeds"]
    assert [p["fitness"] for p in lives] == reeval["fitness"]
    df = build_table("composition", [out], tiny_cfg, expect=expected)
    assert len(df) == 2 * 5 and set(df.actor) == {"hierarchy", "expert_1", "expert_2", "expert_3", "colour_map"}
    for p in lives:  # the best map per sub-task is a valid map; colour_map's fitness is their mean
        assert len(p["maps"]) == 6 and all(len(m) == 4 and set(m) <= {0, 1, 2} for m in p["maps"])
        row = df[(df.rep == p["rep"]) & (df.actor == "colour_map")].iloc[0]
        assert row.fitness == pytest.approx(np.mean(p["map_performance"])) and row.perf_1 == p["map_performance"][0]
    followers = build_table("followers", [out], tiny_cfg, expect=expected)
    assert len(followers) == 6 * 3 * 2 and ((followers.steps >= followers.oracle_steps) | (followers.steps == -1)).all()
    assert (followers[followers.task >= 5].steps == -1).all()  # sub-tasks 5 and 6 need a switch (issue 20)
    again = run_cli("composition", "--config", tiny_file, "--condition", condition, "--run", 0,
                    "--evolution", evo, "--out", tmp_path / "d.mcap", "--quiet")  # fmt: skip
    assert again.returncode == 0, again.stderr
    assert (tmp_path / "d.mcap").read_bytes() == out.read_bytes()
    with pytest.raises(LogError, match="not of run 1"):
        compose(tiny_cfg, condition, 1, tmp_path / "e.mcap", evo, progress=None)


def test_colour_maps_give_the_colour_in_view_to_its_expert():
    """A map's selector picks, with probability ~1, the expert of the colour that fills most
    of the view (one cell, or one of its 9 samples, against less of another), and with no colour
    in view the expert given black; there are E^4 maps."""
    assert len(colour_maps(3)) == 81 and colour_maps(2)[:3] == [(0, 0, 0, 0), (0, 0, 0, 1), (0, 0, 1, 0)]
    mapping = (2, 0, 1, 0)  # red -> 2, green -> 0, blue -> 1, black -> 0
    W = map_selector(mapping, 3)

    def view(**fractions):  # colour -> (cell, fraction) of a 12-cell camera
        x = np.zeros(37)
        x[36] = 1.0
        for colour, (cell, f) in fractions.items():
            x[3 * cell + "rgb".index(colour)] = f
        return x

    for x, expert in (
        (view(r=(0, 1.0)), 2),
        (view(g=(11, 1.0)), 0),
        (view(b=(5, 1 / 9)), 1),
        (view(r=(0, 1.0), b=(1, 0.5)), 2),
        (view(g=(3, 0.3), b=(4, 1.0)), 1),
        (view(), 0),
    ):
        _, p = probabilities(W, x, 0.0)
        assert p.argmax() == expert and p[expert] > 0.999, (x, p)
    _, p = probabilities(map_selector((1, 1, 1, 2), 3), view(), 0.0)
    assert p.argmax() == 2


def test_a_map_of_one_expert_is_that_expert_alone(tiny_cfg):
    """After the same childhood, the map that gives every colour and black to expert j earns
    what expert j alone earns on every sub-task (over the same steps, the same stream)."""
    genome = np.random.default_rng(3).uniform(-1, 1, 3 * 37)
    steps = tiny_cfg.life.adult_steps
    _, alone, fixed = live_alone(
        "reinforcers", genome, 9, tiny_cfg, [map_selector((j,) * 4, 3) for j in range(3)], steps
    )
    assert fixed.shape == (3, 6)
    for j in range(3):
        assert fixed[j].tolist() == alone[j].performance.tolist()
    assert map_steps(tiny_cfg) == min(steps, 2 * tiny_cfg.life.trial_timeout)


def _composition_table():
    """Two experts runs of one life each. Run 0: hierarchy 0.6, experts alone 0.3 and 0.5
    (gain 1.2); run 1: hierarchy 0.4, experts 0.8 and 0.2 (gain 0.5). Expert 1 is best on
    sub-tasks 1-3, expert 2 on 4-6, in each run."""
    rows = []
    for run, (h, e1, e2) in enumerate([(0.6, 0.3, 0.5), (0.4, 0.8, 0.2)]):
        for actor, f, perf in (
            ("hierarchy", h, [h] * 6),
            ("expert_1", e1, [2 * e1] * 3 + [0.0] * 3),
            ("expert_2", e2, [0.0] * 3 + [2 * e2] * 3),
        ):
            rows.append(["experts", run, 0, actor, 7, f, *perf])
    return pd.DataFrame(rows, columns=COMPOSITION_COLUMNS)


def test_composition_gain_by_hand():
    """gain = hierarchy / best single expert per run (1.2 and 0.5); best_per_task is the
    mean over sub-tasks of the best expert alone on each (run 0: (0.6 + 1.0) / 2 = 0.8)."""
    runs = per_run(_composition_table())
    assert runs.gain.tolist() == pytest.approx([1.2, 0.5])
    assert runs.best_single.tolist() == pytest.approx([0.5, 0.8])
    assert runs.best_per_task.tolist() == pytest.approx([0.8, 1.0])
    est = estimates(_composition_table())["experts"]
    assert est["gain"].value == pytest.approx(0.85) and est["gain"].n == 2
    means = task_means(_composition_table(), "experts")
    assert means.loc["best_single", "perf_1"] == pytest.approx((0.6 + 1.6) / 2)


def test_colour_map_gain_by_hand_leaves_the_other_measures():
    """With colour_map rows (run 0: 0.9, run 1: 1.2), best_map and map_gain (1.8 and 1.5)
    join the measures; every other measure, CI included, is what it was without them."""
    plain = _composition_table()
    rows = [["experts", run, 0, "colour_map", 7, f, *[f] * 6] for run, f in enumerate([0.9, 1.2])]
    more = pd.concat([plain, pd.DataFrame(rows, columns=COMPOSITION_COLUMNS)], ignore_index=True)
    runs = per_run(more)
    assert runs.best_map.tolist() == pytest.approx([0.9, 1.2]) and runs.map_gain.tolist() == pytest.approx([1.8, 1.5])
    assert per_run(plain).map_gain.isna().all()
    est, base = estimates(more)["experts"], estimates(plain)["experts"]
    assert set(base) == {"hierarchy", "best_single", "best_per_task", "gain"}
    assert {m: est[m] for m in base} == base and est["map_gain"].value == pytest.approx(1.65)
    assert task_means(more, "experts").loc["best_single", "perf_1"] == pytest.approx((0.6 + 1.6) / 2)


def test_composition_shows_in_c1_and_c5_details_and_leaves_their_verdicts(tmp_path):
    """With the composition and followers tables, C1's and C5's details gain their
    read-outs and C1's metrics end with the gain of each condition in the table; the rows
    (verdict cells included) and every other metric stay as they were."""
    from test_claims import _tables

    tables = _tables({"reinforcers": 4, "experts": 15, "experts_selector": 30})
    plain = c1.compute(tables)
    more = c1.compute(tables | {"composition": _composition_table()})
    assert c1.rows(plain) == c1.rows(more)
    added = c1.metrics(more)[len(c1.metrics(plain)) :]
    assert c1.metrics(more)[: len(c1.metrics(plain))] == c1.metrics(plain)
    assert [(m["metric"], m["n"], m["verdict"]) for m in added] == [("gain_experts", 2, c1.verdict(plain))]
    assert added[0]["value"] == pytest.approx(0.85) and added[0]["lo"] <= 0.85 <= added[0]["hi"]
    assert "composition gain" not in c1.details(plain)
    assert "| experts | 0.500 (95% CI" in c1.details(more) and "0.85 (95% CI" in c1.details(more)
    followers = pd.DataFrame(
        [[5, "red", "left", "R>G", 30, -1], [5, "green", "left", "R>G", 30, 40]], columns=FOLLOWER_COLUMNS
    )
    lines = task_details(_composition_table(), "experts") + follower_details(followers)
    assert "| 1 | 0.500 | 1.100 | 0.45 |" in lines and "| 5 | R>G | 30 | green left (40) |" in lines


def test_single_followers_see_the_same_through_the_kernel_camera():
    """An oracle trial with the kernel's camera (as followers_table runs them) is the
    trial with the reference camera: same steps, path and followers (sub-task 3, red)."""
    cfg = Config()
    task = Floor(cfg.arena).subtasks()[2]
    for hand in HANDS:
        assert trial(cfg, task, hand, "R", kernel_camera(cfg)) == trial(cfg, task, hand, "R")


def test_adult_selector_tool_keeps_the_childhood_and_varies_only_the_adult_phase(tiny_log, tmp_path):
    """tools/adult_selector.py on a run folder: the variant that sets the adult keys to their
    own values gives the published lives number for number (same childhood); another critic
    rate, or the option-style selector, gives another fitness over the same best expert
    alone; gain is over the best expert alone; a key outside the adult phase is refused."""
    import importlib.util
    import shutil

    import yaml

    from helpers import ROOT, TINY

    spec = importlib.util.spec_from_file_location("adult_selector", ROOT / "tools/adult_selector.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    (tmp_path / "config").mkdir()
    (tmp_path / "config/compose.yaml").write_text(yaml.safe_dump(TINY))
    (tmp_path / "evolution/experts").mkdir(parents=True)
    shutil.copy(tiny_log("experts", 0), tmp_path / "evolution/experts/run0.mcap")
    same = tool.parse_variant("life.adult_steps=600; learning.selector_critic_lr_adult=0.02")
    variants = [
        same,
        *map(tool.parse_variant, ("learning.selector_critic_lr_adult=0.2", "learning.adult_selector=option")),
    ]
    rows = tool.explore(tmp_path, variants, ("experts",), None)
    published, again, other, option = rows
    assert option["best_single"] == published["best_single"] and option["fitness"] != published["fitness"]
    assert published["variant"] == "" and again["fitness"] == published["fitness"] != other["fitness"]
    assert published["gain"] == published["fitness"] / published["best_single"]
    assert published["greedy_gain"] == published["greedy"] / published["best_single"]
    assert again["greedy"] == published["greedy"] != other["greedy"]  # the read-out of what each learned
    assert published["first"] == published["last"] == pytest.approx(published["fitness"])  # 600 steps: one window
    assert "| experts | as published | 1 |" in tool.table(rows)
    with pytest.raises(Exception, match="KEY one of"):
        tool.parse_variant("learning.gamma=0.5")
    # windows of 1000 steps over 2500: the last one is 500 steps long
    from types import SimpleNamespace

    cfg = Config.from_dict({"life": {"adult_steps": 2500, "window": 1000}})
    life = SimpleNamespace(adult=[SimpleNamespace(rewards=np.array([1, 2, 3]))] * 6)
    assert tool.window(life, cfg, [0.01] * 6, 0) == pytest.approx(0.1)
    assert tool.window(life, cfg, [0.01] * 6, -1) == pytest.approx(0.6)
