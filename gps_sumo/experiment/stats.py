"""Across-seed statistics of learning curves (rliable style): IQM, bootstrap CIs, thresholds.

NaN convention: a NaN entry means "this seed has no value here" (e.g. a grid point outside a
run's env-step range, see :func:`interpolate_curves`). :func:`iqm`, :func:`nanmean` and
:func:`bootstrap_ci` ignore NaN entries; a column with no non-NaN seed gives NaN.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from typing import Literal

import numpy as np

from gps_sumo.errors import GpsSumoError

__all__ = [
    "bootstrap_ci",
    "final_cost",
    "final_window_cost",
    "interpolate_curves",
    "iqm",
    "nanmean",
    "resolve_stat",
    "steps_to_converge",
    "steps_to_stay_below",
    "steps_to_threshold",
]

Stat = Callable[..., np.ndarray]


def iqm(values: np.ndarray, axis: int | None = None) -> np.ndarray:
    """Interquartile mean, ignoring NaN: mean of the sorted values after cutting ``floor(n/4)``
    from each end (``n`` = non-NaN count). Equals ``scipy.stats.trim_mean(x, 0.25)`` (rliable's
    IQM) when there is no NaN. ``axis=None`` flattens. All-NaN slices give NaN.
    """
    x = np.asarray(values, dtype=float)
    if axis is None:
        x = x.reshape(-1)
        axis = 0
    x = np.moveaxis(x, axis, -1)
    s = np.sort(x, axis=-1)  # NaN sorts last
    n = np.sum(~np.isnan(s), axis=-1)
    cut = n // 4
    idx = np.arange(s.shape[-1])
    mask = (idx >= cut[..., None]) & (idx < (n - cut)[..., None])
    count = mask.sum(axis=-1)
    total = np.where(mask, s, 0.0).sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(count > 0, total / np.maximum(count, 1), np.nan)
    return out if out.ndim else np.float64(out)


def nanmean(values: np.ndarray, axis: int | None = None) -> np.ndarray:
    """Mean ignoring NaN; all-NaN slices give NaN without a RuntimeWarning."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanmean(np.asarray(values, dtype=float), axis=axis)


def resolve_stat(stat: str | Stat) -> Stat:
    """``'iqm'`` -> :func:`iqm`, ``'mean'`` -> :func:`nanmean`; a callable ``(x, axis)`` as is."""
    if callable(stat):
        return stat
    table = {"iqm": iqm, "mean": nanmean}
    if stat not in table:
        raise GpsSumoError(f"stat: must be 'iqm' or 'mean', got {stat!r}")
    return table[stat]


def bootstrap_ci(
    values: np.ndarray,
    stat: str | Stat = iqm,
    n_boot: int = 2000,
    ci: float = 0.95,
    rng: np.random.Generator | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Percentile bootstrap CI of ``stat`` over seeds. ``values (n_seeds, n_points)`` ->
    ``low (n_points,), high (n_points,)``.

    Seeds (rows) are resampled with replacement, jointly for all points, as rliable does for a
    single task (stratification over tasks is trivial here: one panel = one task). NaN entries
    are ignored by the statistic; columns with no non-NaN seed give NaN bounds; a column with
    one seed gives a zero-width interval.
    """
    stat_fn = resolve_stat(stat)
    x = np.asarray(values, dtype=float)
    if x.ndim == 1:
        x = x[:, None]
    if x.ndim != 2 or x.shape[0] == 0:
        raise ValueError(f"values must have shape (n_seeds >= 1, n_points), got {x.shape}")
    if not 0.0 < ci < 1.0:
        raise ValueError(f"ci must be in (0, 1), got {ci}")
    rng = np.random.default_rng(0) if rng is None else rng
    n_seeds, n_points = x.shape
    # Chunk so that (chunk, n_seeds, n_points) stays ~ 8e6 floats.
    chunk = max(1, int(8e6 // max(1, n_seeds * n_points)))
    boots = np.empty((n_boot, n_points))
    for start in range(0, n_boot, chunk):
        stop = min(n_boot, start + chunk)
        idx = rng.integers(0, n_seeds, size=(stop - start, n_seeds))
        boots[start:stop] = stat_fn(x[idx], axis=1)
    tail = 100.0 * (1.0 - ci) / 2.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns
        low = np.nanpercentile(boots, tail, axis=0)
        high = np.nanpercentile(boots, 100.0 - tail, axis=0)
    return low, high


def interpolate_curves(
    curves: Sequence[tuple[np.ndarray, np.ndarray]],
    grid: np.ndarray,
    kind: Literal["linear", "step"] = "linear",
) -> np.ndarray:
    """Put each run's ``(env_steps (n_i,), cost (n_i,))`` on a common ``grid (G,)`` ->
    ``(n_runs, G)``.

    ``linear`` interpolates between evaluations; ``step`` holds the last evaluation at or
    before each grid point. Only within each run's ``[first, last]`` env_steps: NaN outside
    (no extrapolation). Points whose cost is NaN (failed evaluations) are dropped first.
    """
    grid = np.asarray(grid, dtype=float).reshape(-1)
    if kind not in ("linear", "step"):
        raise GpsSumoError(f"interpolation kind: must be 'linear' or 'step', got {kind!r}")
    out = np.full((len(curves), grid.size), np.nan)
    for i, (steps, cost) in enumerate(curves):
        s = np.asarray(steps, dtype=float).reshape(-1)
        c = np.asarray(cost, dtype=float).reshape(-1)
        if s.shape != c.shape:
            raise ValueError(f"curve {i}: env_steps {s.shape} and cost {c.shape} differ in shape")
        ok = ~np.isnan(c) & ~np.isnan(s)
        s, c = s[ok], c[ok]
        if s.size == 0:
            continue
        if np.any(np.diff(s) < 0):
            raise GpsSumoError(f"curve {i}: env_steps must be non-decreasing")
        inside = (grid >= s[0]) & (grid <= s[-1])
        if kind == "linear":
            out[i, inside] = np.interp(grid[inside], s, c)
        else:
            j = np.searchsorted(s, grid[inside], side="right") - 1
            out[i, inside] = c[j]
    return out


def steps_to_threshold(env_steps: np.ndarray, cost: np.ndarray, threshold: float) -> float:
    """First ``env_steps`` at which ``cost <= threshold``; NaN if never (NaN costs never count)."""
    s = np.asarray(env_steps, dtype=float).reshape(-1)
    c = np.asarray(cost, dtype=float).reshape(-1)
    hit = np.flatnonzero(c <= threshold)
    return float(s[hit[0]]) if hit.size else float("nan")


def steps_to_stay_below(env_steps: np.ndarray, cost: np.ndarray, threshold: float) -> float:
    """First ``env_steps`` from which every later ``cost <= threshold`` (to the run's end); NaN
    if the last evaluation is above it. A NaN cost counts as above. Unlike
    :func:`steps_to_threshold` one lucky evaluation of a noisy learner does not count."""
    s = np.asarray(env_steps, dtype=float).reshape(-1)
    c = np.asarray(cost, dtype=float).reshape(-1)
    return _start_of_final_run(s, c <= threshold)  # NaN -> False


def _start_of_final_run(env_steps: np.ndarray, inside: np.ndarray) -> float:
    """``env_steps (n,)`` of the first of the trailing run of True in ``inside (n,)``; NaN if
    ``inside`` is empty or ends False."""
    if not inside.size or not inside[-1]:
        return float("nan")
    outside = np.flatnonzero(~inside)
    return float(env_steps[0 if outside.size == 0 else outside[-1] + 1])


def final_cost(cost: np.ndarray, n_final: int = 3) -> float:
    """Mean of the last ``n_final`` non-NaN evaluations (NaN if there are none)."""
    c = np.asarray(cost, dtype=float).reshape(-1)
    c = c[~np.isnan(c)]
    return float(c[-n_final:].mean()) if c.size else float("nan")


def final_window_cost(env_steps: np.ndarray, cost: np.ndarray, frac: float = 0.2) -> float:
    """Mean of the non-NaN evaluations ``cost (n,)`` at ``env_steps (n,) >= (1 - frac) * the
    last such env_steps`` (at least the last one; NaN if there are none). Unlike
    :func:`final_cost`'s fixed count, comparable across algorithms whose evaluations are spaced
    differently (GPS: every 200-440 steps, CEM: every ~25-50, SAC: every ``sac.eval_every``)."""
    s = np.asarray(env_steps, dtype=float).reshape(-1)
    c = np.asarray(cost, dtype=float).reshape(-1)
    ok = np.isfinite(c)
    s, c = s[ok], c[ok]
    if not c.size:
        return float("nan")
    window = s >= (1.0 - frac) * s[-1]
    return final_cost(c[window], n_final=int(window.sum()))


def steps_to_converge(
    env_steps: np.ndarray,
    cost: np.ndarray,
    rel: float = 0.10,
    n_final: int = 3,
    atol: float = 0.0,
) -> float:
    """First ``env_steps`` from which the cost stays within the final band until the end.

    ``final`` = :func:`final_cost` (mean of the last ``n_final`` evaluations); the band is
    ``|cost - final| <= max(rel * |final|, atol)``. Returns the env_steps of the earliest
    evaluation such that it and every later one are inside the band; NaN if even the last one
    is not (a noisy tail) or there is no data. A NaN cost counts as outside the band.
    """
    s = np.asarray(env_steps, dtype=float).reshape(-1)
    c = np.asarray(cost, dtype=float).reshape(-1)
    final = final_cost(c, n_final)
    if np.isnan(final):
        return float("nan")
    band = max(rel * abs(final), atol)
    return _start_of_final_run(s, np.abs(c - final) <= band)  # NaN -> False
