"""The logs and tables of the studies beyond the paper (experiments/beyond.py).

An arm's log (`tdcbim beyond`) holds, beside the usual /learning/curve messages of its
learning tests (condition: the arm's name), two channels of its own:
    /beyond/arm        tdcbim.BeyondArm: what the arm is (reinforcers, childhood signal,
                       number of experts, the unlearnable expert) and the colour each
                       expert's reinforcer rewards
    /beyond/childhood  tdcbim.BeyondChildhood: one learning test's childhood, per window,
                       colour in view and expert: picks, and the sums of that expert's TD
                       error and reinforcer reward over its learning steps begun with that
                       colour in view

Tables (tables.BUILDERS has them too, for `tdcbim aggregate` and `tdcbim audit`):
    beyond_arms       one row per (arm, expert): arm, reinforcers, signal, experts,
                      unlearnable, unlearnable_expert, expert, colour (1 red, 2 green,
                      3 blue; -1 where its reinforcer rewards no colour of its own)
    beyond_childhood  one row per (arm, learning test, window, colour, expert): condition
                      (the arm), run, test, window, colour, expert, picks, td, r
"""

from __future__ import annotations

import pandas as pd

from tdcbim.config import Config
from tdcbim.data.logs import LogError, _ints, _nums, _record
from tdcbim.data.tables import _LOG, BEYOND_ARM_COLUMNS, BEYOND_CHILDHOOD_COLUMNS, _payloads, _Read, _unique

_cube = {"type": "array", "items": {"type": "array", "items": _nums}}  # windows x colours x experts

# topic -> schema, as logs.write_log takes further channels
SCHEMAS = {
    "/beyond/arm": _record(
        "tdcbim.BeyondArm",
        "One arm of a study beyond the paper: what lives its learning tests",
        arm={"type": "string"},
        reinforcers={"type": "string", "description": "handmade, evolved (a run's elite) or random (drawn genes)"},
        signal={"type": "string", "description": "the childhood selector's reward (life.childhood_signal)"},
        experts={"type": "integer", "minimum": 1},
        unlearnable={"type": "string", "description": "none, noise or zero"},
        unlearnable_expert={"type": "integer", "description": "-1 where none"},
        colours={**_ints, "description": "per expert: the colour its reinforcer rewards (1-3), -1 where none"},
    ),
    "/beyond/childhood": _record(
        "tdcbim.BeyondChildhood",
        "One learning test's childhood per window, colour in view and expert: picks, TD and reward sums",
        condition={"type": "string"},
        run={"type": "integer"},
        test={"type": "integer"},
        window={"type": "integer"},
        picks=_cube,
        td=_cube,
        r=_cube,
    ),
}

ARM_COLUMNS, CHILDHOOD_COLUMNS = BEYOND_ARM_COLUMNS, BEYOND_CHILDHOOD_COLUMNS


def arms_table(paths, cfg: Config | None = None, config_name: str = "") -> pd.DataFrame:
    return arms_from_read(_Read(paths, "learn", cfg, config_name))


def arms_from_read(read: _Read) -> pd.DataFrame:
    rows = []
    for path, _, messages in read.logs:
        msgs = [m.payload for m in messages if m.topic == "/beyond/arm"]
        if len(msgs) != 1:
            raise LogError(f"{path}: holds {len(msgs)} /beyond/arm messages, not one (not an arm's log?)")
        a = msgs[0]
        head = [a[k] for k in ARM_COLUMNS[:6]]
        rows += [[*head, e, int(c), path] for e, c in enumerate(a["colours"])]
    df = pd.DataFrame(rows, columns=[*ARM_COLUMNS, _LOG])
    return _unique(df.sort_values(["arm", "expert"], kind="stable", ignore_index=True), ["arm", "expert"])


def childhood_table(paths, cfg: Config | None = None, config_name: str = "") -> pd.DataFrame:
    return childhood_from_read(_Read(paths, "learn", cfg, config_name))


def childhood_from_read(read: _Read) -> pd.DataFrame:
    rows = []
    for path, p in _payloads(read, "/beyond/childhood", "beyond arm's"):
        head = [p["condition"], p["run"], p["test"]]
        for w, (picks_w, td_w, r_w) in enumerate(zip(p["picks"], p["td"], p["r"])):
            for c, (picks_c, td_c, r_c) in enumerate(zip(picks_w, td_w, r_w)):
                rows += [[*head, w, c, e, n, td, r, path] for e, (n, td, r) in enumerate(zip(picks_c, td_c, r_c))]
    df = pd.DataFrame(rows, columns=[*CHILDHOOD_COLUMNS, _LOG])
    key = CHILDHOOD_COLUMNS[:6]
    return _unique(df.sort_values(key, kind="stable", ignore_index=True), key)
