"""The typed run configuration: one frozen dataclass per section, validated once, round-tripped
through config.yaml, older config.yaml layouts still readable."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from gps_sumo.errors import ConfigError
from gps_sumo.experiment.config import (
    LEGACY_KEYS,
    RunConfig,
    config_from_dict,
    resolve_config,
)
from gps_sumo.learners import TRAINERS
from gps_sumo.run_config import StopSettings
from gps_sumo.sections import parse_section, section_fields

# a run folder's config.yaml as written before the typed config (the GPS benchmark's junction
# seed 0 of c004b6b, kept here since its stored result was re-run)
STORED_CONFIG = Path(__file__).parent / "fixtures" / "config_before_typed_config.yaml"


def test_defaults_resolve_to_typed_sections() -> None:
    config = resolve_config()
    assert isinstance(config, RunConfig) and config.algo == "gps" and config.seed == 0
    assert config.steps == TRAINERS["gps"].default_steps
    for name, cls in TRAINERS.items():
        assert isinstance(config.settings(name), cls.Settings)
    assert config.settings().seed == 0  # hidden: the learner sets the run's seed
    assert "seed" not in config.to_dict()["gps"] and "eta_search" not in config.to_dict()["gps"]
    assert resolve_config(None, {"algo": "cem"}).steps == TRAINERS["cem"].default_steps


def test_round_trip_through_yaml() -> None:
    config = resolve_config(None, {"algo": "cem", "seed": 4, "gps.global_hidden": [8, 8],
                                   "cem.population": 6, "pd.k_dy": 0.4,
                                   "env.sim.horizon": 30})
    text = yaml.safe_dump(config.to_dict(), sort_keys=True)
    again = config_from_dict(yaml.safe_load(text), "test")
    assert again == config
    assert again.settings("gps").global_hidden == (8, 8) and again.pd.k_dy == 0.4
    assert again.env_overrides == {"sim.horizon": 30}


def test_a_config_yaml_written_before_the_typed_config_still_loads() -> None:
    stored = yaml.safe_load(STORED_CONFIG.read_text())
    config = config_from_dict(stored, str(STORED_CONFIG))
    assert config.pd.k_dy == stored["gps"]["k_dy"] and config.pd.k_v == stored["gps"]["k_v"]
    assert config.settings().kl_step == stored["gps"]["kl_step"]
    assert config.steps == stored["steps"] and config.scenario == stored["scenario"]


@pytest.mark.parametrize(("overrides", "message"), [
    ({"gps.kl_step": "abc"}, "gps.kl_step: must be a number, got 'abc'"),
    ({"seed": 1.5}, "seed: must be an integer, got 1.5"),
    ({"obstacle": "maybe"}, "obstacle: must be true or false, got 'maybe'"),
    ({"gps.global_hidden": 5}, "gps.global_hidden: must be a list of integers, got 5"),
    ({"gps.step_actual": "exact"}, "gps.step_actual: must be 'laplace' | 'mc'"),
    ({"cem.population": 0}, "cem.population"),
    ({"eval.episodes": 0}, "eval.episodes: must be in [1, 1000], got 0"),
    ({"pd.k_dy": "x"}, "pd.k_dy: must be a number"),
    ({"gps.k_dy": 0.3}, "'gps.k_dy' was renamed or removed (use 'pd.k_dy')"),
    ({"sac.checkpoint_every": 5}, "'sac.checkpoint_every' was renamed or removed (it is gone)"),
    ({"nope": 1}, "unknown key 'nope'"),
    ({"cem.init_variance": 0.1}, "unknown key 'cem.init_variance'"),
])
def test_bad_values_are_one_line_errors_naming_the_key(overrides: dict, message: str) -> None:
    with pytest.raises(ConfigError) as info:
        resolve_config(None, overrides)
    assert message in str(info.value) and "\n" not in str(info.value)


def test_every_legacy_key_is_gone_from_its_old_section() -> None:
    for (section, key), target in LEGACY_KEYS.items():
        assert key not in section_fields(TRAINERS[section].Settings)
        if target is not None:
            assert target[1] in resolve_config().to_dict()[target[0]]


@pytest.mark.parametrize("values", [[1, 2], 5, "abc", ("a", 1)])
def test_a_section_that_is_not_a_mapping_is_a_config_error(values: object) -> None:
    with pytest.raises(ConfigError, match=r"^stop: must be a mapping of keys to values, got "):
        parse_section(StopSettings, values, "stop")  # type: ignore[arg-type]
    assert parse_section(StopSettings, None, "stop") == StopSettings()
