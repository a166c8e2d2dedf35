# What a published run put back by tools/publish.py --restore holds. It is rebuilt from
# its logs, with no simulation: restore writes RESTORED, the log folders it put back. One
# published before the best curve (no best_curve/ logs) is rebuilt without it
# (BEST_CURVE, best_curve.smk); anywhere else the default target makes it (delete
# RESTORED to have a restored run's made). ROOT: a sweep point's folder (freshness.smk).

import json

RESTORED = f"{ROOT}results/restored.json"


def restored_without(folder):
    """Whether results/ holds a published run, restored, without logs in `folder`."""
    try:
        with open(RESTORED) as fh:
            return folder not in json.load(fh)["logs"]
    except (OSError, ValueError, KeyError, TypeError):
        return False


BEST_CURVE = not restored_without("best_curve")
