"""``np.interp`` of one float in plain Python (numpy is slow on scalars: the per-step paths)."""

from __future__ import annotations

import bisect
from collections.abc import Sequence


def interp_scalar(x: float, xs: Sequence[float], fs: Sequence[float]) -> float:
    """Piecewise-linear ``f(x)`` through ``(xs (n,), fs (n,))`` (``xs`` increasing), held at the
    ends: the same formula as ``np.interp``, so the same float."""
    j = bisect.bisect_right(xs, x)
    if j == 0:
        return fs[0]
    if j == len(xs):
        return fs[-1]
    x0 = xs[j - 1]
    slope = (fs[j] - fs[j - 1]) / (xs[j] - x0)
    return slope * (x - x0) + fs[j - 1]
