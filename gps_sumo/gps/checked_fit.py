"""A dynamics fit checked against the samples it was fitted on.

With few samples an iteration the per-step fit leans on the GMM prior in the directions the
samples did not spread in. Where the prior's (cross-time) correlations do not hold at that
step the fitted model can amplify those directions over the horizon, and its Laplace estimate
of the very policy that produced the batch is then far from the batch's Monte Carlo cost
(issue #14: 3,079 against 280 on one roundabout seed's first fit; 0.9-1.5x on the other 49 fits
of 10 seeds). Trajectory optimisation under such a model spends its KL step on dynamics that
are not there. The check raises the fit's ridge 10x at a time until the fit reproduces the
batch's cost within a factor, which a fit that explains its own data does at the first try.
Where the cost has penalties the quadratic model cannot carry (the overtaking tasks' crashes) it
fires on most iterations (docs/overtaking.md): a larger ridge there is the rule, not the
exception.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from gps_sumo.errors import ConfigError
from gps_sumo.gps.dynamics import LinearGaussianDynamics, fit_dynamics
from gps_sumo.gps.gmm_prior import GMMPrior
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.gps.samples import SampleBatch
from gps_sumo.gps.traj_opt import CostQuadratic, expected_cost


@dataclass(frozen=True)
class CheckedFit:
    """The fit kept, the ridge it used, and its Laplace cost of the sampled policy."""

    dynamics: LinearGaussianDynamics
    reg: float
    laplace_cost: float


def cost_mismatch(laplace_cost: float, mc_cost: float) -> float:
    """``|log(laplace / mc)|``: how far a fit's estimate is off the measured cost (a factor of
    e^x either way); infinite where the estimate is not positive (a broken quadratic model)."""
    if not (laplace_cost > 0 and mc_cost > 0 and math.isfinite(laplace_cost)):
        return math.inf
    return abs(math.log(laplace_cost / mc_cost))


def check_fit_settings(tolerance: float, reg: float, max_reg: float) -> None:
    """One-line errors for a tolerance that is neither 0 nor > 1, or, with the check on,
    ``max_reg < reg``."""
    if tolerance != 0 and not tolerance > 1:
        raise ConfigError(f"gps.dyn_fit_tolerance: 0 (off) or a factor > 1, got {tolerance!r}")
    if tolerance and max_reg < reg:
        raise ConfigError(f"gps.dyn_reg_max: must be >= gps.dyn_reg {reg!r}, got {max_reg!r}")


def fit_dynamics_checked(
    samples: SampleBatch,
    prior: GMMPrior | None,
    policy: LinearGaussianPolicy,
    cost: CostQuadratic,
    *,
    reg: float,
    tolerance: float,
    max_reg: float,
    x0_var_floor: float = 1e-6,
) -> CheckedFit:
    """:func:`fit_dynamics` at ridge ``reg``; while the fit's Laplace cost of ``policy`` (the
    policy that sampled ``samples``, its cost quadratised as ``cost``) is off the samples' mean
    cost by more than a factor ``tolerance``, refit at 10x the ridge, up to ``max_reg``.

    Returns the first fit within the tolerance, or, if none is, the one closest to the measured
    cost. ``tolerance`` 0 turns the check off: one fit at ``reg`` (cbfinn's), as without it.
    """
    check_fit_settings(tolerance, reg, max_reg)
    ridges = [reg]
    while tolerance and ridges[-1] * 10 <= max_reg * (1 + 1e-9):
        ridges.append(float(f"{ridges[-1] * 10:.12g}"))  # 1e-6, 1e-5, ... without float drift
    mc = samples.mean_cost()
    fits = []
    for r in ridges:
        dyn = fit_dynamics(samples, prior, reg=r, x0_var_floor=x0_var_floor)
        fits.append(CheckedFit(dyn, r, expected_cost(policy, dyn, cost)))
        if not tolerance or cost_mismatch(fits[-1].laplace_cost, mc) <= math.log(tolerance):
            return fits[-1]
    return min(fits, key=lambda f: cost_mismatch(f.laplace_cost, mc))
