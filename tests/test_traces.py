"""Tracing records every step of the chosen segments without changing the life."""

import numpy as np
import pytest

from tdcbim.config import Config
from tdcbim.experiments.traces import SEGMENTS, trace_life
from tdcbim.model.life import live, random_genome


@pytest.fixture(scope="module")
def cfg():
    from helpers import TINY

    return Config.from_dict(TINY)


def test_tracing_does_not_change_the_life(cfg):
    genome = random_genome("reinforcers", cfg, np.random.default_rng(3))
    plain = live("reinforcers", genome, 5, cfg)
    seen = []
    traced = live(
        "reinforcers",
        genome,
        5,
        cfg,
        trace_child=([(0, 200), (2800, 3000)], lambda *a: seen.append(a[0])),
        trace_task=lambda k: ([(400, 600)], lambda *a: None),
    )
    assert seen == list(range(200)) + list(range(2800, 3000))
    assert traced.fitness == pytest.approx(plain.fitness, abs=1e-12)
    assert np.abs(traced.brain.Wa - plain.brain.Wa).max() < 1e-9
    assert np.array_equal(traced.child.picks, plain.child.picks)


def test_segments_hold_the_steps_the_config_names(cfg):
    genome = random_genome("reinforcers", cfg, np.random.default_rng(4))
    tr = trace_life(cfg, genome, 0)
    assert tuple(tr) == SEGMENTS
    n, m = cfg.trace.childhood_steps, cfg.trace.adult_steps
    C, S = cfg.life.childhood_steps, cfg.learning_test.steps
    assert list(tr["childhood_start"]["t"]) == list(range(n))
    assert list(tr["childhood_end"]["t"]) == list(range(C - n, C))
    for k in range(1, 7):
        seg = tr[f"task_{k}"]
        assert list(seg["t"]) == list(range(S - m, S))
        assert seg["prob"].shape == (m, 3) and np.allclose(seg["prob"].sum(axis=1), 1)
        assert np.all(np.isnan(seg["td_expert"]))  # experts do not learn in adulthood
        assert set(np.unique(seg["reward"][np.isfinite(seg["reward"])])) <= {0.0, 1.0}
    start = tr["childhood_start"]
    assert np.isnan(start["td_expert"][0]) and np.all(np.isfinite(start["td_expert"][1:]))
    assert np.all(np.abs(start["reinforcer"]) <= 1) and set(np.unique(start["floor"])) <= {0, 1, 2, 3}
    # childhood TD-CB-IM: the selector's reward is the acting expert's TD error (eq. 3)
    assert np.array_equal(start["reward"][1:], start["td_expert"][1:])


def test_trace_log_puts_the_segments_back_to_back_and_names_each(cfg, tmp_path):
    """In the trace log the segments follow each other in log time (a step 0.1 s, at most
    GAP_NS between two), each named on /trace/segment at its first step; every step has
    one /trace/step, /robot/pose and /robot message at the same time, and the robot's
    colour is its selected expert's."""
    from tdcbim.constants import EXPERT_RGB
    from tdcbim.data.logs import read_messages
    from tdcbim.experiments.jobs import trace
    from tdcbim.experiments.traces import GAP_NS, STEP_NS

    out = trace(cfg, [], tmp_path / "h.mcap", progress=None, learner="handmade")
    msgs = list(read_messages(out))
    by_topic = {}
    for m in msgs:
        by_topic.setdefault(m.topic, []).append(m)
    steps = by_topic["/trace/step"]
    n = 2 * cfg.trace.childhood_steps + 6 * cfg.trace.adult_steps
    assert len(steps) == len(by_topic["/robot/pose"]) == len(by_topic["/robot"]) == n
    times = [m.log_time for m in steps]
    assert times == [m.log_time for m in by_topic["/robot"]] == [m.log_time for m in by_topic["/robot/pose"]]
    gaps = set(np.diff(times))
    assert gaps == {STEP_NS, STEP_NS + GAP_NS}  # back to back, a short gap between segments
    assert times[-1] == (n - 1) * STEP_NS + (len(SEGMENTS) - 1) * GAP_NS
    names = [m.payload["message"].split(":")[0] for m in by_topic["/trace/segment"]]
    assert names == list(SEGMENTS)
    firsts = {m.payload["segment"]: m.log_time for m in reversed(steps)}
    assert [m.log_time for m in by_topic["/trace/segment"]] == [firsts[s] for s in SEGMENTS]
    for step, robot in zip(steps[:50], by_topic["/robot"][:50]):
        colour = robot.payload["entities"][0]["cylinders"][0]["color"]
        assert (colour["r"], colour["g"], colour["b"]) == EXPERT_RGB[step.payload["expert"]]


def test_the_foxglove_layout_shows_what_the_trace_log_holds():
    """docs/foxglove-layout.json: every panel is placed, every topic it names is a trace
    log's, and every plotted field is one of /trace/step's."""
    import json
    import re

    from helpers import ROOT
    from tdcbim.data.logs import SCHEMAS, TOPICS

    layout = json.loads((ROOT / "docs/foxglove-layout.json").read_text())
    placed = re.findall(r'"([A-Za-z0-9]+![a-z]+)"', json.dumps(layout["layout"]))
    assert sorted(placed) == sorted(layout["configById"])
    text = json.dumps(layout["configById"])
    topics = set(re.findall(r'"(/[a-z/]+)[".\[]', text)) - {"/move_base_simple/goal", "/clicked_point", "/initialpose"}
    assert topics and topics <= set(TOPICS), topics - set(TOPICS)
    fields = set(re.findall(r"/trace/step\.([a-z_]+)", text))
    assert fields and fields <= set(SCHEMAS["tdcbim.TraceStep"]["properties"])
