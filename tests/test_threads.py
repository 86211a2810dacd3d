"""Threads per process (gps_sumo/threads.py): the setting and its errors, that it reaches
numpy's BLAS and torch, and that metrics do not depend on it (bit for bit)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from threadpoolctl import threadpool_info

from gps_sumo.cli import main
from gps_sumo.errors import ConfigError
from gps_sumo.experiment.metrics import TIMING_COLUMNS, read_metrics
from gps_sumo.threads import DEFAULT_THREADS, ENV_VAR, limit_threads, thread_count


def test_thread_count_sources(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(ENV_VAR, raising=False)
    assert thread_count() == DEFAULT_THREADS == 1
    monkeypatch.setenv(ENV_VAR, "3")
    assert thread_count() == 3
    assert thread_count(2) == 2  # --threads wins over the environment
    for bad in ("abc", "0", "-1", "1.5"):
        monkeypatch.setenv(ENV_VAR, bad)
        with pytest.raises(ConfigError, match=ENV_VAR):
            thread_count()
    with pytest.raises(ConfigError, match="--threads"):
        thread_count(0)


def test_limit_reaches_blas_and_torch(monkeypatch: pytest.MonkeyPatch) -> None:
    import torch

    monkeypatch.delenv(ENV_VAR, raising=False)
    before = torch.get_num_threads()
    try:
        for n in (2, 1):
            assert limit_threads(n) == n
            blas = [p for p in threadpool_info() if p["user_api"] == "blas"]
            assert blas and all(p["num_threads"] == n for p in blas)
            assert torch.get_num_threads() == n
            assert os.environ["OMP_NUM_THREADS"] == os.environ[ENV_VAR] == str(n)
    finally:
        limit_threads(1)
        torch.set_num_threads(before)


def test_bad_threads_flag_is_one_line_error(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["train", "--algo", "gps", "--threads", "0", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--threads" in err
    assert not any(tmp_path.iterdir())


@pytest.mark.sumo
def test_metrics_do_not_depend_on_threads(tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    runs = {}
    try:
        for n in (2, 1):
            argv = ["train", "--algo", "gps", "--scenario", "straight", "--steps", "240",
                    "--set", "env.sim.horizon=30", "--set", "gps.global_epochs=5",
                    "--threads", str(n), "--out", str(tmp_path / f"t{n}")]
            assert main(argv) == 0
            runs[n] = read_metrics(Path(capsys.readouterr().out.strip().splitlines()[-1])
                                   / "metrics.csv")
    finally:
        limit_threads(1)
    columns = [c for c in runs[1] if c not in TIMING_COLUMNS]
    assert "global_cost_mean" in columns and len(runs[1]["cost_mean"]) == 3
    for column in columns:
        np.testing.assert_array_equal(runs[2][column], runs[1][column], err_msg=column)
