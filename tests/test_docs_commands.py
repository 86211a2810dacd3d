"""The tutorials' runnable commands run, in their short versions (issue #30).

A tutorial marks a ```bash block runnable with an HTML comment on the line before it::

    <!-- runnable: short="train: --steps 1; eval: --episodes 1" expect="runs/*/*/*/metrics.csv" -->

``short`` says, per ``gps-sumo`` subcommand, the options that make the command short: an option
the command already has gets the short value, one it lacks is appended (``--set`` is always
appended, and a later ``--set`` of a key wins). The block runs as one bash script
(``set -euo pipefail``) in a fresh folder, with ``configs/`` and ``sweeps/`` linked in and
``gps-sumo`` a shell function that applies ``short`` and runs this tree's ``gps_sumo.cli`` (this
file, run as a script). ``expect`` lists globs, relative to that folder, that must match after
the block: the files the tutorial says the commands write.

A ```python block may be marked too: ``setup`` is bash run first (with the same ``gps-sumo`` and
``short``, e.g. to train the run the snippet loads), and a quoted path with ``…`` in it (as
``"runs/mixed/gps/seed0-…/global_policy.pt"``) is the one file that matches it with ``…`` read
as ``*``. The snippet then runs as a script in that folder.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
DOC_DIRS = ("docs/tutorials", "docs/howto")
MARKER = re.compile(r'<!-- runnable:(?P<attrs>[^>]*)-->\s*\n```(?P<lang>bash|python)\n'
                    r'(?P<body>.*?)\n```', re.DOTALL)
ELIDED_PATH = re.compile(r'"([^"\n]*…[^"\n]*)"')
ATTR = re.compile(r'(\w+)="([^"]*)"')


@dataclass(frozen=True)
class RunnableBlock:
    """One runnable block: its page, index on the page, script, short options and expected
    files. ``short`` maps a subcommand to its option tokens, e.g. ``{"train": ("--steps",
    "200")}``."""

    page: str
    index: int
    script: str
    short: dict[str, tuple[str, ...]]
    expect: tuple[str, ...]
    lang: str = "bash"
    setup: str = ""

    @property
    def id(self) -> str:
        return f"{self.page}#{self.index}"


def parse_short(text: str) -> dict[str, tuple[str, ...]]:
    """``"train: --steps 200; eval: --episodes 1"`` -> ``{"train": ("--steps", "200"), ...}``."""
    out: dict[str, tuple[str, ...]] = {}
    for part in filter(None, (p.strip() for p in text.split(";"))):
        sub, sep, opts = part.partition(":")
        if not sep or not sub.strip():
            raise ValueError(f"runnable short: {part!r} is not 'SUBCOMMAND: OPTIONS'")
        out[sub.strip()] = tuple(shlex.split(opts))
    return out


def runnable_blocks(text: str, page: str) -> list[RunnableBlock]:
    """The runnable blocks of one Markdown page, in order."""
    blocks = []
    for i, m in enumerate(MARKER.finditer(text)):
        attrs = dict(ATTR.findall(m["attrs"]))
        blocks.append(RunnableBlock(page=page, index=i, script=m["body"],
                                    short=parse_short(attrs.get("short", "")),
                                    expect=tuple(attrs.get("expect", "").split()),
                                    lang=m["lang"], setup=attrs.get("setup", "")))
    return blocks


def shorten(argv: list[str], short: dict[str, tuple[str, ...]]) -> list[str]:
    """``argv`` (the arguments after ``gps-sumo``) with the short options of its subcommand:
    an ``--opt VALUE`` pair replaces the value of an ``--opt`` already there (or is appended);
    ``--set`` pairs are always appended."""
    if not argv or argv[0] not in short:
        return list(argv)
    out = list(argv)
    tokens = short[argv[0]]
    if len(tokens) % 2:
        raise ValueError(f"runnable short for {argv[0]!r}: options must be '--opt VALUE' pairs")
    for opt, value in zip(tokens[::2], tokens[1::2], strict=True):
        if opt != "--set" and opt in out[1:]:
            out[out.index(opt, 1) + 1] = value
        else:
            out += [opt, value]
    return out


def resolve_elided(script: str, folder: Path) -> str:
    """``script`` with each quoted path containing ``…`` replaced by the one file under
    ``folder`` that it matches (``…`` read as ``*``)."""
    def one(m: re.Match[str]) -> str:
        found = sorted(folder.glob(m[1].replace("…", "*")))
        if len(found) != 1:
            raise AssertionError(f"{m[1]!r} matches {len(found)} files under {folder}")
        return repr(str(found[0]))
    return ELIDED_PATH.sub(one, script)


def all_blocks() -> list[RunnableBlock]:
    blocks = []
    for d in DOC_DIRS:
        for page in sorted((REPO / d).glob("*.md")):
            blocks += runnable_blocks(page.read_text(encoding="utf-8"),
                                      str(page.relative_to(REPO)))
    return blocks


BLOCKS = all_blocks()


def test_parse_and_shorten() -> None:
    text = ('text\n<!-- runnable: short="train: --steps 200 --set a.b=1; eval: --episodes 1" '
            'expect="runs/x" -->\n```bash\nRUN=$(gps-sumo train --steps 1000)\n```\n'
            '```bash\ngps-sumo never run\n```\n')
    (block,) = runnable_blocks(text, "page.md")
    assert block.script == "RUN=$(gps-sumo train --steps 1000)"
    assert block.short == {"train": ("--steps", "200", "--set", "a.b=1"),
                           "eval": ("--episodes", "1")}
    assert block.expect == ("runs/x",)
    assert shorten(["train", "--steps", "1000", "--plot"], block.short) == [
        "train", "--steps", "200", "--plot", "--set", "a.b=1"]
    assert shorten(["eval", "RUN"], block.short) == ["eval", "RUN", "--episodes", "1"]
    assert shorten(["oracle", "--episodes", "9"], block.short) == ["oracle", "--episodes", "9"]
    (py,) = runnable_blocks('<!-- runnable: setup="gps-sumo x" -->\n```python\nprint(1)\n```',
                            "p.md")
    assert (py.lang, py.setup, py.script) == ("python", "gps-sumo x", "print(1)")
    with pytest.raises(ValueError, match="SUBCOMMAND"):
        parse_short("--steps 200")


def test_every_tutorial_has_a_runnable_block() -> None:
    pages = {b.page for b in BLOCKS}
    tutorials = {str(p.relative_to(REPO)) for p in (REPO / "docs/tutorials").glob("*.md")
                 if "gps-sumo train" in p.read_text(encoding="utf-8")}
    assert tutorials, "no tutorial found"
    assert tutorials <= pages, f"tutorials with no runnable block: {sorted(tutorials - pages)}"


@pytest.mark.sumo
@pytest.mark.parametrize("block", BLOCKS, ids=[b.id for b in BLOCKS])
def test_tutorial_block_runs(block: RunnableBlock, tmp_path: Path) -> None:
    for name in ("configs", "sweeps"):
        (tmp_path / name).symlink_to(REPO / name)
    prelude = (f'set -euo pipefail\n'
               f'gps-sumo() {{ {shlex.quote(sys.executable)} {shlex.quote(__file__)} "$@"; }}\n')
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
               [str(REPO), *filter(None, [os.environ.get("PYTHONPATH")])]),
           "GPS_SUMO_DOCS_SHORT": repr(block.short)}

    def run(cmd: list[str]) -> None:
        proc = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True,
                              timeout=300)
        assert proc.returncode == 0, f"{block.id} failed:\n{proc.stderr[-3000:]}"
        assert "Traceback" not in proc.stderr

    if block.lang == "bash":
        run(["bash", "-c", prelude + block.script + "\n"])
    else:
        if block.setup:
            run(["bash", "-c", prelude + block.setup + "\n"])
        snippet = tmp_path / "snippet.py"
        snippet.write_text(resolve_elided(block.script, tmp_path), encoding="utf-8")
        run([sys.executable, str(snippet)])
    for pattern in block.expect:
        assert list(tmp_path.glob(pattern)), f"{block.id}: nothing matches {pattern}"


if __name__ == "__main__":  # the tests' gps-sumo: apply the block's short options, then run
    import ast

    sys.argv = ["gps-sumo", *shorten(sys.argv[1:],
                                     ast.literal_eval(os.environ.get("GPS_SUMO_DOCS_SHORT", "{}")))]
    from gps_sumo.cli import console_main

    console_main()
