"""mkdocs hook: the reference pages generated from the code at every build, so they cannot drift.

- ``reference/cli.md``: every ``gps-sumo`` subcommand and option, from
  :func:`gps_sumo.cli.build_parser` (argparse);
- ``reference/config.md``: every run-config key (field, type, default, the doc text), from the
  section dataclasses (:mod:`gps_sumo.run_config`, :mod:`gps_sumo.experiment.config`,
  ``PDGains`` and each learner's ``Settings`` in :data:`gps_sumo.learners.TRAINERS`); the doc
  text is the field's comment in the source (on its line or the lines just above it).

``cli_markdown()`` and ``config_markdown()`` are plain functions (``tests/test_docs_reference.py``
checks them); ``on_files`` is the mkdocs event that adds the pages to the build.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import inspect
import re
import sys
import textwrap
from pathlib import Path
from typing import Any

# the checkout whose code the pages document, whichever gps_sumo the environment has installed
_REPO = str(Path(__file__).resolve().parents[2])

CLI_PAGE = "reference/cli.md"
CONFIG_PAGE = "reference/config.md"


def _cell(text: Any) -> str:
    """One Markdown table cell (pipes escaped, one line)."""
    return " ".join(str(text).split()).replace("|", "\\|")


def _subcommands(parser: argparse.ArgumentParser) -> list[tuple[str, str, argparse.ArgumentParser]]:
    """``(name, help, parser)`` of every subcommand, in the parser's order."""
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    helps = {a.dest: a.help or "" for a in sub._choices_actions}
    return [(name, helps.get(name, ""), p) for name, p in sub.choices.items()]


def _option_row(action: argparse.Action) -> str:
    if action.option_strings:
        flags = ", ".join(f"`{s}`" for s in action.option_strings)
        if action.nargs != 0:
            flags += f" `{action.metavar or action.dest.upper()}`"
    else:
        flags = f"`{action.metavar or action.dest}`"
        if action.nargs in ("+", "*"):
            flags += " …"
    kind = ""
    if action.choices:
        kind = " \\| ".join(f"`{c}`" for c in action.choices)
    elif action.nargs == 0:
        kind = "flag"
    elif action.type is not None:
        kind = getattr(action.type, "__name__", str(action.type))
        kind = {"Path": "path", "int": "integer", "float": "number"}.get(kind, kind)
    if isinstance(action, argparse._AppendAction):
        kind = (kind + ", repeatable").lstrip(", ")
    default = action.default
    shown = ("" if default in (None, False, [], argparse.SUPPRESS) or action.nargs == 0
             else f"`{default}`")
    required = "required" if not action.option_strings and action.nargs not in ("?", "*") else ""
    return (f"| {flags} | {_cell(kind)} | {shown or required} | {_cell(action.help or '')} |")


def cli_markdown() -> str:
    """The CLI reference page: usage and an option table per subcommand."""
    from gps_sumo.cli import build_parser

    parser = build_parser()
    lines = ["# Command line", "",
             "Generated from `gps_sumo.cli.build_parser()` at every docs build "
             "(`docs/hooks/reference.py`): every subcommand and option of `gps-sumo`, as "
             "`gps-sumo SUBCOMMAND --help` prints them. Bad arguments are one line on stderr "
             "and exit code 2.", ""]
    lines += ["| subcommand | what it does |", "|---|---|"]
    subs = _subcommands(parser)
    lines += [f"| [`{name}`](#{name}) | {_cell(text)} |" for name, text, _ in subs]
    for name, text, p in subs:
        usage = p.format_usage().strip().removeprefix("usage: ")
        lines += ["", f"## `{name}` {{#{name}}}", "", text[:1].upper() + text[1:] + ".", "",
                  "```text", textwrap.fill(" ".join(usage.split()), 96, subsequent_indent="    ",
                                           break_on_hyphens=False), "```", "",
                  "| argument | type | default | meaning |", "|---|---|---|---|"]
        lines += [_option_row(a) for a in p._actions if not isinstance(a, argparse._HelpAction)]
    return "\n".join(lines) + "\n"


def _field_comments(cls: type) -> dict[str, str]:
    """``{field: comment}`` for the fields ``cls`` itself declares: the comment on the field's
    line, or the run of comment lines just above it."""
    try:
        source = textwrap.dedent(inspect.getsource(cls))
    except (OSError, TypeError):
        return {}
    lines = source.splitlines()
    node = ast.parse(source).body[0]
    out: dict[str, str] = {}
    for stmt in getattr(node, "body", []):
        if not (isinstance(stmt, ast.AnnAssign) and isinstance(stmt.target, ast.Name)):
            continue
        line = lines[stmt.lineno - 1]
        above: list[str] = []
        k = stmt.lineno - 2
        while k >= 0 and lines[k].strip().startswith("#"):
            above.insert(0, lines[k].strip().lstrip("#").strip())
            k -= 1
        trailing = line.split("  # ", 1)[1].strip() if "  # " in line else ""
        out[stmt.target.id] = " ".join(p for p in (" ".join(above), trailing) if p)
    return out


def _defining_comments(cls: type) -> dict[str, str]:
    """Field comments over the class's bases (a subclass's own comment wins)."""
    merged: dict[str, str] = {}
    for base in reversed(cls.__mro__):
        if dataclasses.is_dataclass(base):
            merged.update({k: v for k, v in _field_comments(base).items() if v or k not in merged})
    return merged


def _default(field: dataclasses.Field) -> str:
    if field.default is not dataclasses.MISSING:
        value = field.default
    elif field.default_factory is not dataclasses.MISSING:
        value = field.default_factory()
    else:
        return "required"
    if isinstance(value, tuple):
        value = list(value)
    return "`null`" if value is None else f"`{value}`".replace("True", "true").replace(
        "False", "false")


def section_rows(cls: type, section: str) -> list[tuple[str, str, str, str]]:
    """``(key, type, default, doc)`` of every configurable field of a section dataclass."""
    from gps_sumo.sections import _type_name, section_fields

    comments = _defining_comments(cls)
    hints = __import__("typing").get_type_hints(cls)
    by_name = {f.name: f for f in dataclasses.fields(cls)}
    rows = []
    for name in section_fields(cls):
        tp = hints.get(name, by_name[name].type)
        rows.append((f"{section}.{name}", _type_name(tp), _default(by_name[name]),
                     comments.get(name, "")))
    return rows


def _top_level_rows() -> list[tuple[str, str, str, str]]:
    """The top-level keys, from the layout block of :mod:`gps_sumo.experiment.config`."""
    import gps_sumo.experiment.config as config

    defaults = config.default_tree()
    rows = []
    for line in (config.__doc__ or "").splitlines():
        key, sep, rest = line.strip().partition(":")
        if not sep or key not in defaults or isinstance(defaults[key], dict):
            continue
        value, _, doc = rest.partition("#")
        default = defaults[key]
        kind = (value.strip() if "|" in value else
                {bool: "true or false", int: "an integer"}.get(type(default), "an integer or null"))
        shown = "null" if default is None else str(default).lower()
        rows.append((key, kind, f"`{shown}`", doc.strip()))
    return rows


def _docstring(cls: type) -> str:
    """The docstring's first paragraph as Markdown (Sphinx roles dropped)."""
    text = " ".join(inspect.cleandoc(cls.__doc__ or "").split("\n\n")[0].split())
    return re.sub(r":(func|mod|class|meth|data|attr):`~?([^`]+)`", r"`\2`", text)


def config_markdown() -> str:
    """The config reference page: one table per section."""
    from gps_sumo.envs.controllers import PDGains
    from gps_sumo.learners import TRAINERS
    from gps_sumo.run_config import EvalSettings, StopSettings

    lines = ["# Config keys", "",
             "Generated from the config dataclasses at every docs build "
             "(`docs/hooks/reference.py`): every key of a run configuration, its type, default "
             "and meaning (the field's comment in the source: `tests/test_docs_reference.py` "
             "fails on a key without one). Set them in a YAML file (`--config FILE`, as "
             "`configs/*.yaml`) or one at a time (`--set gps.kl_step=0.5`); a run folder's "
             "`config.yaml` holds every key, resolved. An unknown key, a wrongly typed value or "
             "a value out of range is a one-line error naming the key, before any folder is "
             "made.", "",
             "Sections: [top level](#top-level), [`eval`](#eval), [`stop`](#stop), "
             "[`env`](#env), [`pd`](#pd), "
             + ", ".join(f"[`{n}`](#{n})" for n in TRAINERS) + ".", ""]

    def table(rows: list[tuple[str, str, str, str]]) -> list[str]:
        out = ["| key | type | default | meaning |", "|---|---|---|---|"]
        out += [f"| `{k}` | {_cell(t)} | {_cell(d)} | {_cell(doc)} |" for k, t, d, doc in rows]
        return out

    lines += ["## Top level {#top-level}", "",
              "From the layout in `gps_sumo/experiment/config.py`; `--algo`, `--scenario`, "
              "`--obstacle`, `--seed` and `--steps` set them on the command line.", ""]
    lines += table(_top_level_rows())
    def section(name: str, cls: type) -> list[str]:
        return [f"## `{name}` {{#{name}}}", "",
                f"`{cls.__module__}.{cls.__name__}`: {_docstring(cls)}", "",
                *table(section_rows(cls, name)), ""]

    lines += ["", *section("eval", EvalSettings), *section("stop", StopSettings)]
    lines += ["## `env` {#env}", "",
              "Any `scenario.yaml` key, dotted, overriding the scenario: `--set "
              "env.sim.horizon=40`, `--set env.cost.alpha_lat=2`, `--set "
              "env.observation=preview`. Validated by the scenario when the env is built; "
              "every key is in [Scenario keys](../scenario_format.md).", ""]
    for name, cls in [("pd", PDGains), *((n, t.Settings) for n, t in TRAINERS.items())]:
        lines += section(name, cls)
    return "\n".join(lines)


def on_files(files: Any, config: Any) -> Any:
    """mkdocs event: add the generated reference pages."""
    from mkdocs.structure.files import File

    if _REPO not in sys.path:  # (mkdocs takes back what a hook adds to sys.path on loading)
        sys.path.insert(0, _REPO)

    for path, render in ((CLI_PAGE, cli_markdown), (CONFIG_PAGE, config_markdown)):
        files.append(File.generated(config, path, content=render()))
    return files
