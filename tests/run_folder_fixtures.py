"""Shared by the run-folder safety tests (#28): tiny GPS and CEM runs, a hostile pickle, and the
one-line-error check."""

from __future__ import annotations

import pickle
import shutil
from pathlib import Path
from typing import Any

import pytest

from gps_sumo.cli import main

TINY = ["--scenario", "straight", "--set", "env.sim.horizon=20", "--set", "eval.episodes=1"]
GPS_RUN = ["train", "--algo", "gps", *TINY, "--set", "gps.global_epochs=5", "--steps", "80"]
CEM_RUN = ["train", "--algo", "cem", *TINY, "--steps", "80"]


class Touch:
    """Unpickling this touches ``marker`` (a stand-in for any code a crafted file runs)."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self) -> tuple[Any, tuple[str]]:
        return exec, (f"import pathlib; pathlib.Path({str(self.marker)!r}).touch()",)


def hostile(marker: Path) -> bytes:
    """A pickle whose load would touch ``marker`` and then return a plausible payload."""
    return pickle.dumps({"kind": "linear_gaussian", "payload": Touch(marker)}, protocol=4)


def train_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A one-round GPS run (with its network) and a one-round CEM run (for a module fixture)."""
    out = tmp_path_factory.mktemp("runs")
    result = {}
    for name, argv in (("gps", GPS_RUN), ("cem", CEM_RUN)):
        assert main([*argv, "--out", str(out / name)]) == 0
        (result[name],) = (out / name).glob("*/*/*")
    return result


def copy_run(run: Path, tmp_path: Path, name: str = "run") -> Path:
    dst = tmp_path / name
    shutil.copytree(run, dst, ignore=shutil.ignore_patterns(".lock"))
    return dst


def run_files(run: Path) -> dict[str, bytes]:
    """Every file of a run folder (but its lock) by relative path, with its bytes."""
    return {str(p.relative_to(run)): p.read_bytes() for p in sorted(run.rglob("*"))
            if p.is_file() and p.name != ".lock"}


def one_line_error(capsys: pytest.CaptureFixture[str], argv: list[str], *match: str) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.startswith("gps-sumo: error: "), err
    assert err.count("\n") == 1, err
    for text in match:
        assert text in err, err
    assert "weights_only=False" not in err and "allow_pickle=True" not in err
    return err
