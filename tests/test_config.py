"""Config: validation messages that name the key, defaults kept where a key is absent, the
schema from the same fields."""

import dataclasses

import jsonschema
import pytest

from tdcbim.config import STAGES, Config, ConfigError, fingerprint_of, recon_table, schema


@pytest.mark.parametrize(
    "data, message",
    [
        ({"life": {"adult_step": 5}}, "life.adult_step: unknown key"),
        ({"lif": {}}, "lif: unknown key"),
        ({"life": {"adult_steps": -3}}, "life.adult_steps: -3 is outside the allowed range [1, "),
        ({"life": {"adult_steps": 2.5}}, "life.adult_steps: expected an integer"),
        ({"learning": {"gamma": "high"}}, "learning.gamma: expected a number in [0.0, 0.999]"),
        ({"learning": {"gamma": 1.5}}, "learning.gamma: 1.5 is outside"),
        ({"life": {"childhood_signal": "fun"}}, "life.childhood_signal: expected one of td, abs_td"),
        ({"learning": {"adult_selector": "held"}}, "learning.adult_selector: expected one of step, option, got 'held'"),
        ({"life": 3}, "life: expected a mapping"),
    ],
)
def test_bad_values_name_the_key_and_range(data, message):
    with pytest.raises(ConfigError) as err:
        Config.from_dict(data)
    assert message in str(err.value)


def test_partial_config_keeps_other_defaults():
    """One key given: it changes, and every other value is the default."""
    c = Config.from_dict({"life": {"adult_steps": 100}})
    assert c.life.adult_steps == 100
    assert c.replace(life__adult_steps=Config().life.adult_steps) == Config()


def test_missing_file_and_bad_yaml(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        Config.from_file(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("life: [1, 2\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        Config.from_file(bad)


def test_schema_accepts_defaults_and_refuses_what_from_dict_refuses():
    s = schema()
    jsonschema.validate(Config().to_dict(), s)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"life": {"adult_steps": 0}}, s)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"lif": {}}, s)


def test_every_field_is_tagged_and_documented():
    rows = recon_table()
    assert len(rows) > 30
    for key, _, tag, doc in rows:
        assert tag in ("FACT", "RECON", "RUN") and doc, key


def test_config_is_frozen_and_hashable():
    c = Config()
    with pytest.raises(AttributeError):
        c.life.n_experts = 4
    assert hash(c) == hash(Config())
    assert c.replace(life__n_experts=2).life.n_experts == 2


def test_docs_list_every_config_value():
    """docs/model.md lists every config key with its default and tag."""
    from pathlib import Path

    text = (Path(__file__).parents[1] / "docs" / "model.md").read_text()
    for key, default, tag, _ in recon_table():
        assert f"| `{key}` | {default} | {tag} |" in text, key


def test_numbers_written_as_text_are_read_as_numbers_and_nothing_else_is():
    """Snakemake's --config passes nested values as strings ('{generations: 10}')."""
    cfg = Config.from_dict({"evolution": {"generations": "10", "mutation_sd": "0.3"}, "learning": {"gamma": "9e-1"}})
    assert cfg.evolution.generations == 10 and cfg.evolution.mutation_sd == 0.3 and cfg.learning.gamma == 0.9
    for bad in ("ten", "1.5", "nan", ""):
        with pytest.raises(ConfigError, match="evolution.generations: expected an integer"):
            Config.from_dict({"evolution": {"generations": bad}})
    with pytest.raises(ConfigError, match="learning.gamma: expected a number"):
        Config.from_dict({"learning": {"gamma": "inf"}})


def test_stages_list_the_sections_they_read_in_the_config_order():
    sections = [f.name for f in dataclasses.fields(Config)]
    for stage, reads in STAGES.items():
        assert [s for s in sections if s in reads] == list(reads), stage
    assert list(STAGES["report"]) == sections  # the audit and the claims read every log and table
    assert set(sections) - set(STAGES["trace"]) == {"best_curve"}
    assert set(sections) - set(STAGES["evolve"]) == {"learning_test", "trace", "best_curve"}
    assert set(sections) - set(STAGES["learn"]) == {"trace", "best_curve"}
    assert STAGES["compose"] == STAGES["evolve"]
    assert set(STAGES["reevaluate"]) - set(STAGES["evolve"]) == {"best_curve"}
    cfg = Config()
    assert cfg.stage_dict("report") == cfg.to_dict()
    assert list(cfg.stage_dict("evolve")) == list(STAGES["evolve"])
    other = cfg.replace(best_curve__every=5)
    assert other.stage_dict("report") == other.to_dict() and "best_curve" in other.stage_dict("reevaluate")


def test_added_options_leave_the_default_config_and_its_fingerprints_as_they_were():
    """arena.layout, evolution.mutated_genes, life.reinforcer_credit and
    learning.adult_selector, added after the published runs, are left out of the mapping
    while at their default, so those runs' logs and fingerprints stay valid; set, they are
    written and change the fingerprint. So is the best_curve section, whole: only the best
    curve's stage and the report read it."""
    cfg = Config()
    before = dataclasses.asdict(cfg)  # every field: the mapping before the options were added
    del before["arena"]["layout"], before["evolution"]["mutated_genes"], before["life"]["reinforcer_credit"]
    del before["learning"]["adult_selector"]
    del before["best_curve"]  # a section added whole: left out while all of it is at its default
    assert cfg.to_dict() == before
    assert Config.from_dict(cfg.to_dict()) == cfg
    for key, value in (
        ("arena__layout", "junctions"),
        ("evolution__mutated_genes", 11.0),
        ("life__reinforcer_credit", "distance"),
        ("learning__adult_selector", "option"),
    ):
        other = cfg.replace(**{key: value})
        section, name = key.split("__")
        assert other.to_dict()[section][name] == value
        assert Config.from_dict(other.to_dict()) == other
        assert other.fingerprint("evolve") != cfg.fingerprint("evolve")
    assert cfg.fingerprint("evolve") == fingerprint_of({k: before[k] for k in STAGES["evolve"]})
    for stage in ("learn", "trace", "compose", "report"):  # no stage made before it reads it at its default
        assert cfg.fingerprint(stage) == fingerprint_of({k: before[k] for k in STAGES[stage] if k != "best_curve"})
    for key, value in (("best_curve__lives", 8), ("best_curve__every", 10)):
        other = cfg.replace(**{key: value})
        assert other.to_dict()["best_curve"] == {key.split("__")[1]: value}
        assert Config.from_dict(other.to_dict()) == other
        assert other.fingerprint("reevaluate") != cfg.fingerprint("reevaluate")
        assert other.fingerprint("report") != cfg.fingerprint("report")
        assert all(other.fingerprint(s) == cfg.fingerprint(s) for s in ("evolve", "learn", "trace", "compose"))
    with pytest.raises(ConfigError, match="arena.layout: expected one of rings, junctions"):
        Config.from_dict({"arena": {"layout": "spiral"}})
