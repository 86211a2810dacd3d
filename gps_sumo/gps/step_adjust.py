"""KL step-size (``step_mult``) adaptation from predicted vs actual cost improvement."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from gps_sumo.errors import ConfigError
from gps_sumo.gps.dynamics import LinearGaussianDynamics
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.gps.traj_opt import CostQuadratic, expected_cost


@dataclass(frozen=True)
class StepAdjustment:
    """``predicted_impr = prev_cost - predicted_cost``, ``actual_impr = prev_cost - actual_cost``,
    ``factor`` the clipped multiplier and ``step_mult`` the new clipped step multiplier."""

    prev_cost: float
    predicted_cost: float
    actual_cost: float
    predicted_impr: float
    actual_impr: float
    factor: float
    step_mult: float


def step_multiplier(
    step_mult: float,
    predicted_impr: float,
    actual_impr: float,
    min_step_mult: float = 0.01,
    max_step_mult: float = 10.0,
    min_factor: float = 0.1,
    max_factor: float = 5.0,
) -> tuple[float, float]:
    """``factor = pred / (2 max(1e-4, pred - act))`` clipped to [0.1, 5]; returns ``(factor,
    clip(step_mult * factor, min_step_mult, max_step_mult))``.

    Actual = predicted -> x5 (grow); actual = predicted / 2 -> x1; actual worse -> shrink.
    A non-finite prediction (a fitted model that diverges over the horizon) shrinks by
    ``min_factor``: the model is not to be trusted with a large step.
    """
    if not (0 < min_step_mult <= max_step_mult and 0 < min_factor <= max_factor):
        raise ConfigError("step_multiplier: need 0 < min <= max for step_mult and factor bounds")
    factor = predicted_impr / (2.0 * max(1e-4, predicted_impr - actual_impr))
    if not math.isfinite(factor):
        factor = min_factor
    factor = min(max(factor, min_factor), max_factor)
    return factor, min(max(step_mult * factor, min_step_mult), max_step_mult)


def pooled_start(a: LinearGaussianDynamics, b: LinearGaussianDynamics
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The start distribution ``(mean (dx,), covariance (dx, dx))`` of two fits' batches pooled
    (equal weights): the mean of their means, and their mean covariance plus the spread of the
    two means about it (the moments of the two batches' starts taken together)."""
    mean = 0.5 * (a.x0mu + b.x0mu)
    da, db = a.x0mu - mean, b.x0mu - mean
    cov = 0.5 * (a.x0sigma + b.x0sigma) + 0.5 * (np.outer(da, da) + np.outer(db, db))
    return mean, cov


def with_start(dyn: LinearGaussianDynamics, start: tuple[np.ndarray, np.ndarray]
               ) -> LinearGaussianDynamics:
    """``dyn`` with its start distribution replaced by ``start = (mean (dx,), cov (dx, dx))``."""
    return dataclasses.replace(dyn, x0mu=start[0], x0sigma=start[1])


def on_pooled_start(a: LinearGaussianDynamics, b: LinearGaussianDynamics
                    ) -> tuple[LinearGaussianDynamics, LinearGaussianDynamics]:
    """``(a, b)``, both with the start distribution of their batches pooled
    (:func:`pooled_start`)."""
    start = pooled_start(a, b)
    return with_start(a, start), with_start(b, start)


def laplace_step_adjust(
    step_mult: float,
    prev_policy: LinearGaussianPolicy,
    new_policy: LinearGaussianPolicy,
    prev_dyn: LinearGaussianDynamics,
    prev_cost: CostQuadratic,
    new_dyn: LinearGaussianDynamics,
    new_cost: CostQuadratic,
    actual_cost: float | None = None,
    prev_actual_cost: float | None = None,
    min_step_mult: float = 0.01,
    max_step_mult: float = 10.0,
    pooled_starts: bool = False,
    improvement_margin: float = 0.0,
) -> StepAdjustment:
    """Step adaptation after sampling ``new_policy`` (optimised from ``prev_policy``'s samples).

    Laplace estimates: ``prev`` = prev_policy under the previous fit, ``predicted`` = new_policy
    under the previous fit, ``actual`` = new_policy under the new fit (or, if given, the Monte
    Carlo costs ``actual_cost`` / ``prev_actual_cost`` of the two sample batches).

    Each fit carries the start distribution of its own batch, so with random starts ``actual``
    also moves by how easy the new batch's starts were. ``pooled_starts`` evaluates the three
    Laplace estimates from the two batches' starts pooled (:func:`pooled_start`), so that the
    improvements compare the policies alone.

    ``improvement_margin`` (>= 0) is taken off the actual improvement before the multiplier is
    computed (``actual_impr`` itself is reported as measured): a lower confidence bound, so that an
    improvement within the batches' noise does not grow the step.
    """
    if pooled_starts:
        prev_dyn, new_dyn = on_pooled_start(prev_dyn, new_dyn)
    prev = expected_cost(prev_policy, prev_dyn, prev_cost)
    pred = expected_cost(new_policy, prev_dyn, prev_cost)
    if actual_cost is None:
        act = expected_cost(new_policy, new_dyn, new_cost)
        act_impr = prev - act
    else:
        act = float(actual_cost)
        base = prev if prev_actual_cost is None else float(prev_actual_cost)
        act_impr = base - act
    pred_impr = prev - pred
    factor, new_mult = step_multiplier(step_mult, pred_impr, act_impr - improvement_margin,
                                       min_step_mult, max_step_mult)
    return StepAdjustment(prev, pred, act, pred_impr, act_impr, factor, new_mult)
