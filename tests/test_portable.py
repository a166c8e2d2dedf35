"""The same bits whatever code the libraries pick for this CPU (docs/checks.md).

glibc, NumPy, OpenBLAS and numba each choose their code by CPU at run time, and each can
be told to choose otherwise on this one machine. Under every such setting the model's
numbers must not move: the probe (tests/portable_probe.py) digests a piece of each kind
of simulation, and a part of the tiny run made again under all settings at once is the
tiny run byte for byte. The probe also digests what the libraries' own functions give on
the same points (its "control"): a setting that takes effect on this CPU changes them,
which shows that the setting was not a no-op (on another CPU some are).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from test_workflow import TINY_RUN, compare_runs, snakemake

ROOT = Path(__file__).resolve().parents[1]
AVX512 = "AVX512F AVX512CD AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL"
SETTINGS = {
    "glibc without its FMA, AVX and AVX2 code": {"GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX,-FMA4"},
    "NumPy without AVX-512": {"NPY_DISABLE_CPU_FEATURES": AVX512},
    "NumPy without AVX-512, AVX2 and FMA3": {"NPY_DISABLE_CPU_FEATURES": f"{AVX512} AVX2 FMA3"},
    "OpenBLAS's Prescott kernels": {"OPENBLAS_CORETYPE": "Prescott"},
    "OpenBLAS's SkylakeX kernels": {"OPENBLAS_CORETYPE": "SkylakeX"},
    "numba for a generic x86-64": {"NUMBA_CPU_NAME": "generic"},
}
ALL = {k: v for setting in SETTINGS.values() for k, v in setting.items()} | {
    "NPY_DISABLE_CPU_FEATURES": f"{AVX512} AVX2 FMA3",
    "OPENBLAS_CORETYPE": "Prescott",
}


def probe(env: dict[str, str]) -> dict:
    ran = subprocess.run(
        [sys.executable, str(ROOT / "tests/portable_probe.py")],
        env=os.environ | env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert ran.returncode == 0, ran.stderr[-3000:]
    return json.loads(ran.stdout)


@pytest.fixture(scope="module")
def default():
    return probe({})


@pytest.mark.slow
@pytest.mark.parametrize("name", SETTINGS)
def test_every_kind_of_number_is_the_same_under_each_cpu_dispatch_setting(default, name):
    """Raster, oracle, elementary functions, normal draws, a GA generation, a life of each
    condition and traced steps: the same sha256 as with the libraries' default code."""
    got = probe(SETTINGS[name])
    moved = sorted(k for k in default["control"] if got["control"][k] != default["control"][k])
    changed = sorted(k for k in default["model"] if got["model"][k] != default["model"][k])
    assert changed == [], f"{name}: the model's {changed} changed (the libraries' own {moved} did too)"


@pytest.mark.slow
def test_part_of_the_tiny_run_made_again_under_every_setting_at_once_is_the_same_bytes(tiny_run, tmp_path):
    """The tiny run less one GA run's log (reinforcers run 0), so that its learning tests,
    composition read-out, traces, tables, summary and figures follow it again, made under
    all the settings at once: every log (less the code's revision), table, the summary and
    the figures are the tiny run's."""
    folder = tmp_path / "copy"
    shutil.copytree(tiny_run[0], folder, symlinks=True)
    (folder / "results/evolution/reinforcers/run0.mcap").unlink()
    shutil.rmtree(folder / ".snakemake", ignore_errors=True)
    env = os.environ | ALL
    ran = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "2", *TINY_RUN],
        cwd=folder,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert ran.returncode == 0, ran.stderr[-3000:]
    rules = set(re.findall(r"^(?:local)?rule (\w+):", ran.stderr, flags=re.M))
    assert {"evolve", "learn", "trace", "compose", "summary"} <= rules, rules
    differences, logs, files = compare_runs.compare(tiny_run[0], folder)
    assert differences == [] and logs > 0 and files > 0, differences


def test_snakemake_helper_is_the_workflow_tests_own():
    """The helpers this module borrows from test_workflow (a guard for a rename there)."""
    assert callable(snakemake) and TINY_RUN[0] == "--configfile"
