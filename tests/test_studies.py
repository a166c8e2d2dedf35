"""Beyond the paper (experiments/studies.py, analysis/studies/): the noise and zero
reinforcers in both implementations, the arms, a tiny scope end to end in this process,
the workflow's targets planned, and the analysis on synthetic tables with known answers."""

import copy
import json
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from helpers import TINY, copy_workflow
from tdcbim.analysis import studies as analysis
from tdcbim.analysis.stats import Estimate
from tdcbim.analysis.studies import common, experts, unlearnable
from tdcbim.analysis.studies.figures import FIGURES
from tdcbim.config import Config
from tdcbim.constants import N_INPUTS, SIGNALS
from tdcbim.data.tables import build_table
from tdcbim.experiments import arms, studies
from tdcbim.experiments.handmade import handmade_genome
from tdcbim.model import kernel, reference
from tdcbim.model.bounds import to_upper
from tdcbim.model.life import World, child_params, live
from tdcbim.model.state import Brain, Carry, ChildRecord

STEPS, WINDOW, NOISE, ZERO = 1200, 200, 2, 1


@pytest.fixture(scope="module")
def world():
    return World.build(Config())


def _childhood(world, signal, q, noise=NOISE):
    """The same childhood in the reference and in the kernel: expert ZERO's genes are
    zero (r = 0 always), expert NOISE's reinforcer is noise (its genes would give r near
    1 if they were read); returns the two (brain, carry, record)."""
    rng = np.random.default_rng(3)
    brain = Brain.random(3, 0.1, rng)
    brain.G[:] = rng.uniform(-1, 1, brain.G.shape)
    brain.G[ZERO] = 0.0
    brain.G[NOISE, -1] = 20.0  # bias: tanh(g . x) ~ 1 everywhere, were it used
    u, z = rng.random(STEPS), rng.standard_normal((STEPS, 2))
    p = child_params(world.cfg, signal)._replace(window=WINDOW, noise=noise)
    runs = []
    for impl in (reference, kernel):
        b, c, rec = copy.deepcopy(brain), Carry.start((0.5, 0.22, 0.3), 3), ChildRecord.empty(STEPS // WINDOW, 3)
        for t0 in (0, STEPS // 2):  # two calls: the colour at t - 1 carries across them
            sl = slice(t0, t0 + STEPS // 2)
            impl.childhood(world, b, c, rec, p, u[sl], z[sl], t0, q=None if q is None else q[sl])
        runs.append((b, c, rec))
    return runs


@pytest.mark.parametrize("signal", SIGNALS)
def test_noise_and_zero_reinforcers_agree_in_kernel_and_reference(world, signal):
    q = np.random.default_rng(9).uniform(-1, 1, STEPS)
    (b0, c0, r0), (b1, c1, r1) = _childhood(world, signal, q)
    for x, y in ((b0, b1), (c0, c1), (r0, r1)):
        for name, a in x._asdict().items():
            if a.dtype.kind in "iu" or name == "picks":
                np.testing.assert_array_equal(a, getattr(y, name), err_msg=name)
            else:
                np.testing.assert_allclose(a, getattr(y, name), rtol=0, atol=1e-9, err_msg=name)
    # the noise expert's and the zero expert's rewards are the same numbers, bit for bit
    for name in ("r_sum", "r_colour"):
        np.testing.assert_array_equal(getattr(r0, name)[..., NOISE], getattr(r1, name)[..., NOISE])
        assert not getattr(r0, name)[..., ZERO].any()
    steps = r0.picks[..., NOISE].sum()
    assert steps > 100 and abs(r0.r_sum[:, NOISE].sum()) / steps < 0.2  # U[-1, 1], not tanh(20) ~ 1
    # the colour split sums to the totals
    np.testing.assert_allclose(r0.td_colour.sum(axis=1), r0.td_sum, atol=1e-9)
    np.testing.assert_allclose(r0.r_colour.sum(axis=1), r0.r_sum, atol=1e-9)


def test_without_a_noise_expert_q_is_never_read(world):
    """p.noise = -1: each implementation gives the same bits with or without q."""
    with_q = _childhood(world, "td", np.full(STEPS, 5.0), noise=-1)
    without = _childhood(world, "td", None, noise=-1)
    for (_, _, a), (_, _, b) in zip(with_q, without):
        for name, arr in a._asdict().items():
            np.testing.assert_array_equal(arr, getattr(b, name), err_msg=name)


def test_a_noise_life_is_reproducible_and_its_noise_is_apart(tiny_cfg):
    """Two lives with a noise reinforcer are the same; its rewards are U[-1, 1]; and the
    noise comes from a stream of its own: the same life with that expert's genes zero
    starts from the same weights and pose (the first steps, before it acts, agree)."""
    genes = handmade_genome(3)
    a = live("reinforcers", genes, 5, tiny_cfg, noise_expert=2)
    b = live("reinforcers", genes, 5, tiny_cfg, noise_expert=2)
    np.testing.assert_array_equal(a.child.r_colour, b.child.r_colour)
    np.testing.assert_array_equal(a.brain.Wc, b.brain.Wc)
    mean = a.child.r_sum[:, 2].sum() / a.child.picks[..., 2].sum()
    assert -0.1 < mean < 0.1
    zero = live("reinforcers", np.concatenate([genes[: 2 * N_INPUTS], np.zeros(N_INPUTS)]), 5, tiny_cfg)
    assert a.child.picks[0].sum() == zero.child.picks[0].sum()
    with pytest.raises(ValueError, match="noise_expert"):
        live("experts", np.zeros(3 * 2 * N_INPUTS), 5, tiny_cfg, noise_expert=0)


def test_arms_and_their_genes():
    cfg = Config()
    assert all(a in studies.ARMS for arms in arms.STUDIES.values() for a in arms)
    assert set(arms.STUDIES["ablation"]) == {f"{k}_{s}" for k in ("handmade", "evolved") for s in SIGNALS}
    rows = handmade_genome(3).reshape(3, N_INPUTS)
    six = studies.arm_genome(cfg, studies.ARMS["handmade_td_6"], 0, 0).reshape(6, N_INPUTS)
    np.testing.assert_array_equal(six, np.vstack([rows, rows]))
    noise = studies.ARMS["noise_abs_td"]
    g = studies.arm_genome(cfg, noise, 0, 0).reshape(3, N_INPUTS)
    assert not g[arms.UNLEARNABLE_EXPERT].any() and noise.colours() == [1, 2, -1]
    r3, r12 = (studies.arm_genome(cfg, studies.ARMS[n], 1, 2) for n in ("random_td", "random_td_12"))
    np.testing.assert_array_equal(r3, r12[: 3 * N_INPUTS])  # the 12 begin with the 3
    assert not np.array_equal(r3, studies.arm_genome(cfg, studies.ARMS["random_td"], 1, 3))
    with pytest.raises(ValueError, match="elite"):
        studies.arm_genome(cfg, studies.ARMS["evolved_td"], 0, 0)


def test_a_tiny_scope_runs_into_tables_a_summary_and_figures(tmp_path):
    """Two arms of the unlearnable study, 2 x 1 micro learning tests each: logs, the
    beyond tables (as aggregate and audit build them), the summary and the figure."""
    cfg = Config.from_dict(TINY).replace(
        life__childhood_steps=2000, learning_test__steps=600, learning_test__window=300, learning_test__repeats=1
    )
    logs = [studies.run_arm(cfg, a, tmp_path / f"{a}.mcap", progress=None) for a in ("noise_td", "handmade_td")]
    tables = {name: build_table(name, logs, upper=to_upper) for name in ("beyond_arms", "learning", "beyond_childhood")}
    assert set(tables["learning"].condition) == {"noise_td", "handmade_td"}
    assert len(tables["beyond_childhood"]) == 2 * 2 * 7 * 4 * 3  # arms x tests x windows x colours x experts
    again = build_table("beyond_childhood", logs)
    pd.testing.assert_frame_equal(again, tables["beyond_childhood"])
    md, csv, metrics = (tmp_path / n for n in ("s.md", "s.csv", "m.csv"))
    rows = analysis.write(tables, ["unlearnable"], 1, analysis.scale_text(cfg), md, csv, metrics)
    assert [r["id"] for r in rows] == ["U1", "U3", "U4"]  # no zero arm: no U2
    m = pd.read_csv(metrics)
    assert set(m.arm) == {"noise_td", "handmade_td"} and m.n.max() == 2  # N: where a value is defined
    FIGURES["unlearnable"](analysis.compute(tables, "unlearnable", 1), tmp_path / "fig")
    assert (tmp_path / "fig.png").stat().st_size > 10_000


@pytest.mark.slow
@pytest.mark.parametrize("target, arms, evolves", [("ablation", 8, True), ("unlearnable", 12, False)])
def test_the_targets_plan(tmp_path, target, arms, evolves):
    """A dry run of a target at the tiny scale: its arms, and the evolution only where an
    evolved arm needs it."""
    copy_workflow(tmp_path)
    cmd = [sys.executable, "-m", "snakemake", "-n", target, "--configfile", "config/tiny.yaml"]
    out = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
    counts = dict(re.findall(r"^(\w+)\s+(\d+)$", out.stdout, re.M))
    assert int(counts["study_arm"]) == arms and ("evolve" in counts) == evolves, counts


@pytest.mark.slow
def test_the_old_target_name_plans_what_the_new_one_does(tmp_path):
    """`snakemake beyond`, the old name of the `studies` target, plans the same jobs."""
    copy_workflow(tmp_path)
    plans = {}
    for target in ("studies", "beyond"):
        cmd = [sys.executable, "-m", "snakemake", "-n", target, "--configfile", "config/tiny.yaml"]
        out = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True)
        assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
        plans[target] = dict(re.findall(r"^(\w+)\s+(\d+)$", out.stdout, re.M))
    assert int(plans["studies"]["study_arm"]) == 21 and plans["studies"].pop("studies") == "1"
    assert plans["beyond"].pop("beyond") == "1" and plans["beyond"] == plans["studies"]


# ---------------------------------------------------------------- synthetic tables

UNITS = [(r, t) for r in range(4) for t in range(2)]  # 8 learning tests
WINDOWS = 10


def _synthetic(arm: str, split: bool, td_off: float, perf: float):
    """An arm's rows: on R, G, B each expert c - 1 gets every pick (split) or the picks
    are uniform; 10 black picks per expert per window; expert 2's TD is td_off per
    learning step on black, 0 elsewhere; adult performance `perf` in every window but
    the first (half of it)."""
    rng = np.random.default_rng(0)  # the same noise in every arm: equal performance, zero differences
    child, learn = [], []
    for run, test in UNITS:
        for w in range(WINDOWS):
            for c in range(4):
                for e in range(3):
                    n = 10.0 if c == 0 else (30.0 if e == c - 1 else 0.0) if split else 10.0
                    td = td_off * n if (c == 0 and e == 2) else 0.0
                    child.append([arm, run, test, w, c, e, n, td, -0.5 * n])
            for task in range(1, 7):
                p = perf * (0.5 if w == 0 else 1.0) + rng.normal(0, 0.001)
                learn.append([arm, run, test, task, w, (w + 1) * 100, p, 1.0, p])
    return child, learn


def _tables(specs):
    child, learn, arms = [], [], []
    for arm, split, td_off, perf, signal in specs:
        c, lr = _synthetic(arm, split, td_off, perf)
        child, learn = child + c, learn + lr
        u = 2 if arm.startswith(("noise", "zero")) else -1
        colours = [1, 2, -1 if u == 2 else 3]
        kind = "handmade" if u < 0 else arm.split("_")[0]
        arms += [[arm, "handmade", signal, 3, "none" if u < 0 else kind, u, e, colours[e]] for e in range(3)]
    return {
        "beyond_arms": pd.DataFrame(arms, columns=["arm", *analysis_columns()]),
        "beyond_childhood": pd.DataFrame(
            child, columns=["condition", "run", "test", "window", "colour", "expert", "picks", "td", "r"]
        ),
        "learning": pd.DataFrame(
            learn,
            columns=["condition", "run", "test", "task", "window", "step_end", "rewards", "trials", "performance"],
        ),
    }


def analysis_columns():
    return ["reinforcers", "signal", "experts", "unlearnable", "unlearnable_expert", "expert", "colour"]


def test_the_analysis_gives_known_answers_on_synthetic_tables():
    tables = _tables(
        [
            ("handmade_td", True, -0.2, 0.5, "td"),
            ("handmade_abs_td", False, 0.0, 0.5, "abs_td"),
        ]
    )
    r = analysis.compute(tables, "ablation", seed=1)
    td, ab = r["est"]["handmade_td"], r["est"]["handmade_abs_td"]
    assert td["nmi_end"].value == pytest.approx(1.0) and ab["nmi_end"].value == pytest.approx(0.0, abs=1e-12)
    assert td["distinct"].value == 1.0 and td["track_end"].value == pytest.approx(90 / 120)
    assert td["fitness"].value == pytest.approx(0.5 * 0.95, abs=1e-3)  # the first of 10 windows at half
    assert td["steps90"].value == 200  # 90% of the final first reached in the second window
    d = r["diff"][("handmade_abs_td", "ref")]
    assert d["nmi_end"].differs and d["nmi_end"].est.value == pytest.approx(-1.0)
    assert d["nmi_end"].p < 0.02  # 8 pairs, all one sign
    assert not d["fitness"].differs  # the same performance (up to noise of 0.001)
    assert "NMI end: abs_td lower" in common.answer(r, ["handmade_abs_td"], ("nmi_end",))
    assert "adult fitness: no difference" in common.answer(r, ["handmade_abs_td"], ("fitness",))
    e = analysis.compute(tables, "experts", seed=1)["est"]["handmade_td"]
    assert e["entropy_end"].value == pytest.approx(0.0) and e["match_end"].value == pytest.approx(1.0)


def test_the_unlearnable_analysis_follows_the_replaced_expert():
    tables = _tables(
        [
            ("noise_td", False, 0.0, 0.3, "td"),
            ("handmade_td", True, -0.2, 0.5, "td"),
        ]
    )
    r = analysis.compute(tables, "unlearnable", seed=1)
    noise, base = r["est"]["noise_td"], r["est"]["handmade_td"]
    assert noise["share"].value == pytest.approx(1 / 3) and base["share"].value == pytest.approx(40 / 120)
    assert base["td_u"].value == pytest.approx(-0.2 * 10 / 40)  # blue's: -0.2 on black, 0 on blue
    assert base["td_black"].value == 0 and base["others_match_end"].value == pytest.approx(1.0)
    assert noise["others_match_end"].value == pytest.approx(1 / 3)
    assert noise["others_reward_end"].value == pytest.approx(-0.5)
    assert r["diff"][("noise_td", "base")]["fitness"].differs
    assert "U4" in [row["id"] for row in unlearnable.rows(r)]


def test_the_prototype_rule():
    est = Estimate
    r = {
        "est": {"noise_td": {"share_end": est(0.8, 0.7, 0.9, 8)}, "noise_abs_td": {"share_end": est(0.1, 0.05, 0.2, 8)}}
    }
    assert "is confirmed" in unlearnable.prototype(r)
    r["est"]["noise_abs_td"]["share_end"] = est(0.4, 0.3, 0.5, 8)
    assert "partly confirmed" in unlearnable.prototype(r)
    r["est"]["noise_td"]["share_end"] = est(0.3, 0.2, 0.4, 8)
    assert "is refuted" in unlearnable.prototype(r)


def test_bench_times_the_step_per_number_of_experts(tmp_path):
    from tdcbim.cli import main

    out = tmp_path / "bench.json"
    assert main(["bench", "--experts", "1", "4", "--steps", "2000", "--json", "--out", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["experts"] == [1, 4] and len(data["ns_per_step"]) == 2 and data["cost_vs_first"][0] == 1.0


def test_the_many_experts_study_pairs_plain_arms_only():
    """An unlearnable arm lives the hand-made reinforcers under td with 3 experts too; the
    many-experts study leaves it out."""
    rows = [
        [arm, "handmade", "td", n, kind, u, e, 1 + e % 3]
        for arm, n, kind, u in (
            ("noise_td", 3, "noise", 2),
            ("handmade_td", 3, "none", -1),
            ("handmade_td_6", 6, "none", -1),
        )
        for e in range(n)
    ]
    arms = pd.DataFrame(rows, columns=["arm", *analysis_columns()])
    assert experts.pairs(arms) == [("handmade_td", None), ("handmade_td_6", "handmade_td")]
