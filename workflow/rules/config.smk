# The config, checked before any job: the user's config (as loaded) against the schema,
# then tdcbim's typed config (cross-key checks too), each refusal one line naming the key
# and the allowed values. From here on `config` is the typed, complete one (CFG), and
# SWEEP holds the checked points of config/sweep.yaml. Where this workflow runs as a point
# of the sweep (a module of rules/sweep.smk, named SWEEP_MODULE + the point), POINT is the
# point's name and SWEEP is empty; else POINT is None.

import os
import sys

from jsonschema import ValidationError
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from tdcbim.config import (
    Config,
    ConfigError,
    check_expanded,
    number_from_text,
    read_yaml_file,
    schema,
)
from tdcbim.model.oracle import reward_rates
from tdcbim.experiments.sweep import points as sweep_points


def refuse(said):
    """A config refused: one line on stderr (not Snakemake's four of a WorkflowError with
    its frames), exit status 1, before any job."""
    print(said, file=sys.stderr)
    raise SystemExit(1)


SCHEMA = "../schemas/config.schema.yaml"  # tdcbim's schema(), as a test keeps it


def numbers_read(data, props=schema()["properties"]):
    """The config as loaded, but for numbers written as text (--config gives nested
    values as text), read as tdcbim's typed config reads them."""
    if not isinstance(data, dict):
        return data
    out = {}
    for key, value in data.items():
        sub = props.get(key, {})
        if "properties" in sub:
            out[key] = numbers_read(value, sub["properties"])
        else:
            out[key] = number_from_text(
                value, {"integer": int, "number": float}.get(sub.get("type"))
            )
    return out


def checked_config(raw):
    """The typed, complete config of the user's config `raw` (as loaded): first the
    schema, then tdcbim's own checks (cross-key ones too), each refusal one line naming
    the key. A value the schema refuses is worded by tdcbim where it refuses it too."""
    try:
        validate(numbers_read(raw), SCHEMA, set_default=False)
        refused = None
    except WorkflowError as exc:
        error = exc.__context__  # validate raises it while handling the ValidationError
        if not isinstance(error, ValidationError):
            raise
        where = ".".join(map(str, error.absolute_path))
        said = f"{where}: {error.message}" if where else error.message
        refused = f"{said} (workflow/schemas/config.schema.yaml)"
    try:
        cfg = Config.from_dict(raw).check_experiment()
        reward_rates(cfg)  # every sub-task solvable in this arena
    except ConfigError as exc:
        refuse(f"config: {exc}")
    if refused:
        refuse(f"config: {refused}")
    return cfg


# Snakemake reads the config files its own way (a key given twice: the last one wins;
# `__use_yte__: true`: run as a YTE template first; aliases without a budget); read again
# as tdcbim reads YAML, each is refused (YTE only after Snakemake ran it: see
# docs/provenance-checks.md). An alias bomb in --config itself (Snakemake reads its values
# as YAML too) is refused by the size of what Snakemake made of it, before the schema's
# messages would print its 10^9 values.
for _file in workflow.configfiles:
    try:
        read_yaml_file(_file)
    except ConfigError as exc:
        refuse(f"config: {exc}")
try:
    check_expanded(config, "the config")
except ConfigError as exc:
    refuse(f"config: {exc}")
CFG = checked_config(config)
# from here on the config is typed and complete (--config gives nested values as text)
config.update(CFG.to_dict())

SWEEP_MODULE = "sweep point "
POINT = (
    __name__[len(SWEEP_MODULE) :]
    if isinstance(__name__, str) and __name__.startswith(SWEEP_MODULE)
    else None
)
SWEEP = {}
if POINT is None:
    try:  # the sweep's points (target `sweep`), checked like any config before any job
        # PROJECT: the root Snakefile's folder, whichever Snakefile Snakemake was given
        SWEEP = sweep_points(os.path.join(PROJECT, "config/sweep.yaml"))
    except ConfigError as exc:
        refuse(f"config/sweep.yaml: {exc}")
