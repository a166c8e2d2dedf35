"""One life: fitness in range, seeding, determinism, genome checks, memory."""

import subprocess
import sys

import numpy as np
import pytest

from helpers import TINY
from tdcbim.config import Config
from tdcbim.model.life import CONDITIONS, genes, genome_size, live, random_genome, speed_factors

SMALL = Config().replace(life__childhood_steps=20_000, life__adult_steps=5_000)


@pytest.fixture(scope="module")
def genomes():
    rng = np.random.default_rng(0)
    return {c: (random_genome(c, SMALL, rng) if c != "flat" else None) for c in CONDITIONS}


@pytest.mark.parametrize("condition", CONDITIONS)
def test_same_seed_same_life(condition, genomes):
    """The same seed gives bit-identical fitness and records; another seed differs."""
    a = live(condition, genomes[condition], 5, SMALL)
    b = live(condition, genomes[condition], 5, SMALL)
    c = live(condition, genomes[condition], 6, SMALL)
    assert a.fitness == b.fitness
    for ra, rb in zip(a.adult, b.adult):
        np.testing.assert_array_equal(ra.picks, rb.picks)
        np.testing.assert_array_equal(ra.rewards, rb.rewards)
    assert not all(np.array_equal(ra.picks, rc.picks) for ra, rc in zip(a.adult, c.adult))
    if a.child is not None:
        np.testing.assert_array_equal(a.child.picks, b.child.picks)
        np.testing.assert_array_equal(a.child.td_sum, b.child.td_sum)


@pytest.mark.parametrize("condition", CONDITIONS)
def test_life_records_add_up(condition, genomes):
    """Fitness is the mean of six normalised performances, each >= 0; every step is
    recorded once; the childhood lasts its configured length."""
    r = live(condition, genomes[condition], 1, SMALL)
    assert r.performance.shape == (6,) and (r.performance >= 0).all()
    assert r.fitness == pytest.approx(r.performance.mean())
    for rec in r.adult:
        assert rec.picks.sum() == SMALL.life.adult_steps
        assert rec.rewards.sum() <= rec.trials.sum()
    if condition == "reinforcers":
        assert r.child.picks.sum() == SMALL.life.childhood_steps
    else:
        assert r.child is None


def test_wrong_genome_size_is_refused():
    with pytest.raises(ValueError, match="genome has 111 genes"):
        live("reinforcers", np.zeros(5), 0, SMALL)
    with pytest.raises(ValueError, match="unknown condition"):
        live("nope", None, 0, SMALL)


def test_genome_sizes():
    """E = 3: 3 x 37 reinforcer genes; 3 x 2 x 37 actor genes; + 6 x 3 x 37 selector genes."""
    assert genome_size("reinforcers", 3) == 111
    assert genome_size("experts", 3) == 222
    assert genome_size("experts_selector", 3) == 222 + 666


@pytest.mark.slow
def test_one_life_stays_under_200_mb(tmp_path):
    """A whole default reinforcers life in a fresh process peaks under 200 MB RSS.

    Measured as VmHWM of the child's own address space: ru_maxrss would also count the
    parent's pages at fork time (Linux keeps that high-water mark across exec). Measured
    in a second process, so that numba's cache is warm: compiling the kernel (a fresh
    clone, the first process to need it) is not the life's memory."""
    code = (
        "import numpy as np\n"
        "from tdcbim.config import Config\n"
        "from tdcbim.model.life import live, random_genome\n"
        "cfg = Config()\n"
        "live('reinforcers', random_genome('reinforcers', cfg, np.random.default_rng(0)), 0, cfg)\n"
        "print([l.split()[1] for l in open('/proc/self/status') if l.startswith('VmHWM')][0])\n"
    )
    subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)  # warms the cache
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    peak_mb = int(out.stdout.split()[-1]) / 1024
    assert peak_mb < 200, f"peak RSS {peak_mb:.0f} MB"


def test_the_evolved_speed_credit_adds_one_gene_per_reinforcer():
    """life.reinforcer_credit evolved: a reinforcers genome of 3 x 37 + 3 genes, the last
    three the speed genes (f = clip(0.5 + 0.5 gene, 0, 1)); a life takes it, and the other
    conditions' genomes do not change."""
    cfg = Config.from_dict(TINY).replace(life__reinforcer_credit="evolved")
    assert genome_size("reinforcers", 3, "evolved") == 114 == genes("reinforcers", cfg)
    assert genes("experts", cfg) == genome_size("experts", 3) == 222
    np.testing.assert_array_equal(speed_factors([-3.0, -1.0, 0.0, 1.0, 3.0]), [0.0, 0.0, 0.5, 1.0, 1.0])
    genome = random_genome("reinforcers", cfg, np.random.default_rng(0))
    assert genome.shape == (114,) and 0.0 <= live("reinforcers", genome, 1, cfg).fitness
    with pytest.raises(ValueError, match="has 114 genes"):
        live("reinforcers", genome[:111], 1, cfg)
