"""The docs' generated reference pages (``docs/hooks/reference.py``, issue #30) hold every CLI
option and every config key, each with its meaning, checked against the parser and the section
dataclasses themselves."""

from __future__ import annotations

import argparse
import importlib.util
import re
from pathlib import Path
from types import ModuleType

import pytest

from gps_sumo.cli import build_parser
from gps_sumo.envs.controllers import PDGains
from gps_sumo.experiment.config import default_tree
from gps_sumo.learners import TRAINERS
from gps_sumo.run_config import EvalSettings, StopSettings
from gps_sumo.sections import section_fields

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def hook() -> ModuleType:
    spec = importlib.util.spec_from_file_location("docs_reference_hook",
                                                  REPO / "docs/hooks/reference.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _table_rows(page: str) -> dict[str, list[str]]:
    """``{first cell without backticks: the other cells}`` of every Markdown table row."""
    rows = {}
    for line in page.splitlines():
        if line.startswith("| `"):
            cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
            rows[cells[0].strip("`")] = cells[1:]
    return rows


def test_cli_page_has_every_subcommand_and_option(hook: ModuleType) -> None:
    page = hook.cli_markdown()
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert sub.choices, "no subcommand"
    for name, p in sub.choices.items():
        section = page.split(f"## `{name}` {{#{name}}}", 1)
        assert len(section) == 2, f"no section for {name}"
        body = section[1].split("\n## ", 1)[0]
        for action in p._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            shown = action.option_strings or [action.metavar or action.dest]
            for flag in shown:
                assert f"`{flag}" in body, f"{name}: {flag} missing"
            if action.help:
                assert " ".join(action.help.split()).replace("|", "\\|") in body


def test_config_page_has_every_key_with_its_meaning(hook: ModuleType) -> None:
    rows = _table_rows(hook.config_markdown())
    sections = {"eval": EvalSettings, "stop": StopSettings, "pd": PDGains,
                **{name: trainer.Settings for name, trainer in TRAINERS.items()}}
    expected = [f"{name}.{key}" for name, cls in sections.items() for key in section_fields(cls)]
    expected += [k for k, v in default_tree().items() if not isinstance(v, dict)]
    assert len(expected) > 50
    missing = [k for k in expected if k not in rows]
    assert not missing, f"keys missing from the config page: {missing}"
    no_meaning = [k for k in expected if not rows[k][-1]]
    assert not no_meaning, f"keys without a meaning (add a comment on the field): {no_meaning}"
    assert rows["gps.kl_step"][1] == "`0.2`"  # the default, from the dataclass
    assert rows["gps.kl_step"][0] == "a number"
