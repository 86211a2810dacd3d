"""bench/gps_command.py's import split, on a ``python -X importtime`` log of known times."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parent.parent / "bench"

LOG = """import time: self [us] | cumulative | imported package
import time:       100 |        100 |   numpy._core
import time:        50 |        150 | numpy
import time:      2000 |       2000 |     scipy.stats._stats_py
import time:       300 |       2300 |   scipy.stats
import time:        40 |       2490 | sklearn
some other stderr line
"""


def test_libraries_sum_each_packages_own_times(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.syspath_prepend(str(BENCH))
    import gps_command

    try:
        got = gps_command.libraries_of(LOG)
    finally:
        sys.modules.pop("gps_command", None)
    assert got == pytest.approx({"numpy": 150e-6, "scipy": 2300e-6, "sklearn": 40e-6})
