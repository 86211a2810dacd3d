"""The GPS outer loop (trajectory-optimisation variant): fit dynamics, adapt the step, solve for
eta, emit new linear-Gaussian policies; one :class:`GPS` per training run, checkpointable.

By default the KL bound of condition m is to the policy that sampled its batch. Given
``anchors`` (mirror-descent GPS, :mod:`gps_sumo.gps.mdgps`: the global policy's linearisation
at the batch), the bound is to the anchor instead, and the step size adapts as cbfinn's MDGPS
does: predicted improvement = cost(previous anchor) - cost(previous local policy), actual =
cost(previous anchor) - cost(this anchor), all Laplace estimates (the previous two under the
previous fit, this anchor under the new one)."""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal

from gps_sumo.errors import ConfigError, check_in
from gps_sumo.gps.checked_fit import check_fit_settings, fit_dynamics_checked
from gps_sumo.gps.cost import CostFunction
from gps_sumo.gps.dynamics import LinearGaussianDynamics
from gps_sumo.gps.gmm_prior import GMMPrior, GMMPriorConfig
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.gps.samples import SampleBatch
from gps_sumo.gps.step_adjust import laplace_step_adjust, on_pooled_start, step_multiplier
from gps_sumo.gps.traj_opt import (
    CostQuadratic,
    EtaSearchConfig,
    EtaSearchResult,
    NonPDError,
    expected_cost,
    optimize_eta,
    quadratize_cost,
)

STATE_VERSION = 1


@dataclass(frozen=True)
class GPSConfig:
    """GPS hyper-parameters. ``epsilon = kl_step * step_mult * T`` (kl_step is per time step).

    ``step_actual``: "laplace" (cbfinn: the sampled policy's cost under the new fit) or "mc"
    (the mean charged cost of the batches, which includes penalties outside ``cost_fn``).
    ``step_starts``: the start distribution of the step rule's Laplace estimates, "batch"
    (cbfinn: each fit its own batch's) or "pooled" (the last two batches' starts together, so
    that with random starts the measured improvement does not move with how easy a batch's
    starts were; :func:`~gps_sumo.gps.step_adjust.laplace_step_adjust`).
    ``step_noise_z``: the step rule takes ``step_noise_z`` standard errors of the two batches'
    mean cost off the measured improvement (0, cbfinn's rule: none), so that late iterations,
    whose improvements are within the noise, shrink the step instead of growing it to its cap.
    """

    kl_step: float = 0.2  # KL bound per time step of each local controller's update
    init_eta: float = 1.0  # first value of the KL constraint's dual multiplier eta
    init_step_mult: float = 1.0  # first step multiplier (the first KL step is this x kl_step)
    min_step_mult: float = 0.01  # lower clip of the adapted step multiplier
    max_step_mult: float = 10.0  # upper clip of the adapted step multiplier
    samples_per_condition: int = 4  # episodes sampled per condition and iteration
    use_prior: bool = True  # fit the dynamics under the GMM / normal-inverse-Wishart prior
    gmm_max_clusters: int = 20  # most Gaussians in the dynamics prior's mixture
    gmm_min_samples_per_cluster: int = 40  # transitions per cluster (fewer: fewer clusters)
    max_prior_samples: int = 20  # the prior fits the last this many trajectories
    prior_strength: float = 1.0  # the prior's weight, in pseudo-samples (NIW m = n0)
    gmm_reg_covar: float = 1e-6  # ridge on each mixture covariance (scikit-learn reg_covar)
    gmm_max_iter: int = 100  # EM iterations of the mixture fit
    dyn_reg: float = 1e-6  # ridge of the per-step linear dynamics fit
    dyn_fit_tolerance: float = 0.0  # 0: off (cbfinn); else see gps_sumo.gps.checked_fit
    dyn_reg_max: float = 1e-3  # largest ridge dyn_fit_tolerance may raise dyn_reg to (x10 a try)
    x0_var_floor: float = 1e-6  # added to the fitted start-state variance (x I)
    step_actual: Literal["laplace", "mc"] = "laplace"  # the step rule's actual cost: see above
    step_starts: Literal["batch", "pooled"] = "batch"  # the Laplace estimates' starts: see above
    step_noise_z: float = 0.0  # standard errors off the measured improvement: see above
    eta_search: EtaSearchConfig = field(default_factory=EtaSearchConfig)
    seed: int = 0

    # sane ranges of every setting: (lo, hi, lo excluded); outside them a run is broken or
    # pointless (e.g. kl_step 1e9 lets the policy jump anywhere, eta is searched in 1e-8..1e16)
    RANGES: ClassVar[dict[str, tuple[float, float, bool]]] = {
        "kl_step": (0.0, 10.0, True),
        "init_eta": (1e-8, 1e16, False),
        "init_step_mult": (0.0, 1000.0, True),
        "min_step_mult": (0.0, 1000.0, True),
        "max_step_mult": (0.0, 1000.0, True),
        "samples_per_condition": (1, 10_000, False),
        "gmm_max_clusters": (1, 1000, False),
        "gmm_min_samples_per_cluster": (1, 1_000_000, False),
        "max_prior_samples": (1, 100_000, False),
        "prior_strength": (0.0, 1e6, True),
        "gmm_reg_covar": (0.0, 1.0, True),
        "gmm_max_iter": (1, 100_000, False),
        "dyn_reg": (0.0, 1.0, True),
        "dyn_fit_tolerance": (0.0, 1000.0, False),
        "dyn_reg_max": (0.0, 1.0, True),
        "x0_var_floor": (0.0, 1000.0, True),
        "step_noise_z": (0.0, 10.0, False),
    }

    def __post_init__(self) -> None:
        for name, (lo, hi, lo_open) in self.RANGES.items():
            if getattr(self, name) != "auto":  # a subclass's placeholder, resolved before use
                check_in(f"gps.{name}", getattr(self, name), lo, hi, lo_open=lo_open)
        if self.max_step_mult < self.min_step_mult:
            raise ConfigError(f"gps.max_step_mult: must be >= gps.min_step_mult "
                              f"{self.min_step_mult!r}, got {self.max_step_mult!r}")
        check_fit_settings(self.dyn_fit_tolerance, self.dyn_reg, self.dyn_reg_max)
        if self.step_actual not in ("laplace", "mc"):
            raise ConfigError(f"gps.step_actual: 'laplace' or 'mc', got {self.step_actual!r}")
        if self.step_starts not in ("batch", "pooled"):
            raise ConfigError(f"gps.step_starts: 'batch' or 'pooled', got {self.step_starts!r}")

    def prior_config(self) -> GMMPriorConfig:
        return GMMPriorConfig(
            max_clusters=self.gmm_max_clusters,
            min_samples_per_cluster=self.gmm_min_samples_per_cluster,
            max_samples=self.max_prior_samples,
            strength=self.prior_strength,
            reg_covar=self.gmm_reg_covar,
            max_iter=self.gmm_max_iter,
            seed=self.seed,
        )


@dataclass(frozen=True, eq=False)
class ConditionState:
    """Per-condition state between iterations: ``policy`` is the one to sample next;
    ``sampled_policy``, ``dynamics``, ``cost``, ``mc_cost`` and its standard error ``mc_se``
    describe the last batch;
    ``anchor`` is the KL reference of the last iteration when it was not ``sampled_policy``
    (MDGPS)."""

    policy: LinearGaussianPolicy
    eta: float
    step_mult: float
    sampled_policy: LinearGaussianPolicy | None = None
    dynamics: LinearGaussianDynamics | None = None
    cost: CostQuadratic | None = None
    mc_cost: float | None = None
    anchor: LinearGaussianPolicy | None = None
    mc_se: float | None = None  # standard error of mc_cost


@dataclass(frozen=True)
class ConditionLog:
    """One condition of one iteration. Costs are expected totals over T steps: ``sampled_cost``
    (Laplace, the policy that produced the batch, under the new fit), ``predicted_cost`` (the new
    policy under the new fit), ``mc_cost`` (mean charged cost of the batch); ``predicted_impr`` /
    ``actual_impr`` are those of the step adaptation (NaN on the first iteration); ``dyn_reg`` is
    the ridge of the fit kept (``gps.dyn_reg`` unless the fit check raised it)."""

    condition: int
    kl: float
    epsilon: float
    eta: float
    eta_iterations: int
    eta_converged: bool
    step_mult: float
    sampled_cost: float
    predicted_cost: float
    mc_cost: float
    predicted_impr: float
    actual_impr: float
    dyn_reg: float
    fit_seconds: float
    opt_seconds: float


@dataclass(frozen=True)
class IterationLog:
    """Index of the iteration (0-based) and one :class:`ConditionLog` per condition."""

    iteration: int
    conditions: tuple[ConditionLog, ...]


class GPS:
    """Guided Policy Search with linear-Gaussian controllers, one per condition."""

    def __init__(
        self,
        config: GPSConfig,
        conditions: int,
        init_policies: list[LinearGaussianPolicy],
        cost_fn: CostFunction | Sequence[CostFunction],
        prior_groups: Sequence[int] | None = None,
    ) -> None:
        """``prior_groups[m]``: conditions with the same group share one dynamics prior (fitted
        on all their samples; e.g. several local controllers of one system). Default: one prior
        per condition."""
        if conditions < 1 or len(init_policies) != conditions:
            raise ConfigError(
                f"GPS: need one initial policy per condition ({conditions}), "
                f"got {len(init_policies)}"
            )
        self.config = config
        self.conditions = conditions
        # one cost per condition (Mixed: each scenario has its own v_ref and weights)
        self.cost_fns = list(cost_fn) if isinstance(cost_fn, Sequence) else [cost_fn] * conditions
        if len(self.cost_fns) != conditions:
            raise ConfigError(f"GPS: need one cost function per condition ({conditions}), "
                              f"got {len(self.cost_fns)}")
        self.iteration_count = 0
        self._states = [
            ConditionState(policy=p, eta=config.init_eta, step_mult=config.init_step_mult)
            for p in init_policies
        ]
        groups = list(range(conditions)) if prior_groups is None else list(prior_groups)
        if len(groups) != conditions:
            raise ConfigError(f"GPS: need one prior group per condition ({conditions}), "
                              f"got {len(groups)}")
        by_group = {g: GMMPrior(config.prior_config()) for g in dict.fromkeys(groups)}
        self._priors = [by_group[g] for g in groups]

    def _last_of_group(self, m: int) -> bool:
        """Whether condition ``m`` is the last one sharing its prior (which is refitted then)."""
        return all(self._priors[j] is not self._priors[m] for j in range(m + 1, self.conditions))

    @property
    def policies(self) -> list[LinearGaussianPolicy]:
        """The policies to sample in the next iteration, one per condition."""
        return [s.policy for s in self._states]

    @property
    def states(self) -> tuple[ConditionState, ...]:
        return tuple(self._states)

    def iteration(self, samples: list[SampleBatch],
                  anchors: Sequence[LinearGaussianPolicy] | None = None) -> IterationLog:
        """One GPS iteration from one batch per condition, sampled with :attr:`policies`.

        ``anchors``: one policy per condition to bound the KL to instead of the sampled one
        (MDGPS; then ``kl`` in the log is the KL to the anchor)."""
        if len(samples) != self.conditions:
            raise ConfigError(f"GPS.iteration: need {self.conditions} batches, got {len(samples)}")
        if anchors is not None and len(anchors) != self.conditions:
            raise ConfigError(f"GPS.iteration: need {self.conditions} anchors, got {len(anchors)}")
        if self.config.use_prior:  # each prior sees its conditions' samples before any fit
            for m, batch in enumerate(samples):
                self._priors[m].update(batch.X, batch.U, batch.valid(),
                                       refit=self._last_of_group(m))
        logs = [self._condition_iteration(m, batch, None if anchors is None else anchors[m])
                for m, batch in enumerate(samples)]
        log = IterationLog(iteration=self.iteration_count, conditions=tuple(logs))
        self.iteration_count += 1
        return log

    def _condition_iteration(self, m: int, batch: SampleBatch,
                             anchor: LinearGaussianPolicy | None = None) -> ConditionLog:
        cfg = self.config
        state = self._states[m]
        pol = state.policy
        if (batch.T, batch.dx, batch.du) != (pol.T, pol.dx, pol.du):
            raise ConfigError(
                f"GPS.iteration: condition {m} batch has (T, dx, du) = "
                f"{(batch.T, batch.dx, batch.du)}, policy has {(pol.T, pol.dx, pol.du)}"
            )
        t0 = time.perf_counter()
        prior = self._priors[m] if cfg.use_prior else None
        cost = quadratize_cost(batch, self.cost_fns[m])
        fit = fit_dynamics_checked(batch, prior, pol, cost, reg=cfg.dyn_reg,
                                   tolerance=cfg.dyn_fit_tolerance, max_reg=cfg.dyn_reg_max,
                                   x0_var_floor=cfg.x0_var_floor)
        dyn = fit.dynamics
        mc, mc_se = batch.mean_cost(), batch.mean_cost_se()
        margin = self._improvement_margin(state, mc_se)
        t1 = time.perf_counter()
        step_mult = state.step_mult
        pred_impr = act_impr = float("nan")
        prev_anchor = getattr(state, "anchor", None)  # absent in checkpoints before MDGPS
        if anchor is not None and anchor.T != pol.T:
            raise ConfigError(f"GPS.iteration: condition {m} anchor has T={anchor.T}, "
                              f"policy has T={pol.T}")
        if (anchor is not None and prev_anchor is not None and state.dynamics is not None
                and state.cost is not None):
            step_mult, pred_impr, act_impr = self._anchor_step(state, pol, anchor, dyn, cost, mc,
                                                               margin)
        elif (
            anchor is None
            and state.dynamics is not None
            and state.sampled_policy is not None
            and state.cost is not None
        ):
            adj = laplace_step_adjust(
                step_mult,
                state.sampled_policy,
                pol,
                state.dynamics,
                state.cost,
                dyn,
                cost,
                actual_cost=mc if cfg.step_actual == "mc" else None,
                prev_actual_cost=state.mc_cost if cfg.step_actual == "mc" else None,
                min_step_mult=cfg.min_step_mult,
                max_step_mult=cfg.max_step_mult,
                pooled_starts=cfg.step_starts == "pooled",
                improvement_margin=margin,
            )
            step_mult, pred_impr, act_impr = adj.step_mult, adj.predicted_impr, adj.actual_impr
        epsilon = cfg.kl_step * step_mult * pol.T
        reference = pol if anchor is None else anchor  # MDGPS: the KL to the anchor
        try:
            res = optimize_eta(dyn, cost, reference, epsilon, state.eta, cfg.eta_search)
        except NonPDError:
            # no eta makes the LQG pass well-posed under these fitted dynamics (they blow up
            # over the horizon): keep the sampled policy; the next samples refit the model
            res = EtaSearchResult(pol, cfg.eta_search.max_eta, 0.0, 0, False)
        t2 = time.perf_counter()
        self._states[m] = ConditionState(
            policy=res.policy,
            eta=res.eta,
            step_mult=step_mult,
            sampled_policy=pol,
            dynamics=dyn,
            cost=cost,
            mc_cost=mc,
            anchor=anchor,
            mc_se=mc_se,
        )
        return ConditionLog(
            condition=m,
            kl=res.kl,
            epsilon=epsilon,
            eta=res.eta,
            eta_iterations=res.iterations,
            eta_converged=res.converged,
            step_mult=step_mult,
            sampled_cost=fit.laplace_cost,
            predicted_cost=expected_cost(res.policy, dyn, cost),
            mc_cost=mc,
            predicted_impr=pred_impr,
            actual_impr=act_impr,
            dyn_reg=fit.reg,
            fit_seconds=t1 - t0,
            opt_seconds=t2 - t1,
        )

    def _improvement_margin(self, state: ConditionState, mc_se: float) -> float:
        """``step_noise_z`` standard errors of the difference of the previous and this batch's
        mean costs (0 on the first iteration or with ``step_noise_z`` 0)."""
        z, prev_se = self.config.step_noise_z, state.mc_se
        if z == 0 or prev_se is None:
            return 0.0
        return z * math.hypot(prev_se, mc_se)

    def _anchor_step(self, state: ConditionState, pol: LinearGaussianPolicy,
                     anchor: LinearGaussianPolicy, dyn: LinearGaussianDynamics,
                     cost: CostQuadratic, mc: float,
                     margin: float = 0.0) -> tuple[float, float, float]:
        """MDGPS step adaptation: ``(step_mult, predicted_impr, actual_impr)`` from the previous
        anchor's, the sampled local policy's and the new anchor's Laplace costs (or, with
        ``step_actual="mc"``, the two batches' Monte Carlo costs as the baseline and result);
        ``margin`` is taken off the actual improvement for the multiplier."""
        cfg = self.config
        prev_dyn = state.dynamics
        if cfg.step_starts == "pooled":
            prev_dyn, dyn = on_pooled_start(prev_dyn, dyn)
        prev = expected_cost(state.anchor, prev_dyn, state.cost)
        predicted = expected_cost(pol, prev_dyn, state.cost)
        if cfg.step_actual == "mc" and state.mc_cost is not None:
            pred_impr, act_impr = state.mc_cost - predicted, state.mc_cost - mc
        else:
            pred_impr, act_impr = prev - predicted, prev - expected_cost(anchor, dyn, cost)
        _, step_mult = step_multiplier(state.step_mult, pred_impr, act_impr - margin,
                                       cfg.min_step_mult, cfg.max_step_mult)
        return step_mult, pred_impr, act_impr

    # -- checkpoints -----------------------------------------------------------------------------

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume (config, per-condition states, GMM priors with their
        sklearn models); the cost function is not included."""
        return {
            "version": STATE_VERSION,
            "config": self.config,
            "conditions": self.conditions,
            "iteration_count": self.iteration_count,
            "states": list(self._states),
            "priors": list(self._priors),
        }

    @classmethod
    def from_state(cls, state: dict[str, Any],
                   cost_fn: CostFunction | Sequence[CostFunction]) -> GPS:
        """Inverse of :meth:`state_dict` (pass the same ``cost_fn``)."""
        if state.get("version") != STATE_VERSION:
            raise ConfigError(f"GPS checkpoint: unsupported version {state.get('version')!r}")
        states = state["states"]
        obj = cls(state["config"], state["conditions"], [s.policy for s in states], cost_fn)
        obj._states = list(states)
        obj._priors = list(state["priors"])
        obj.iteration_count = int(state["iteration_count"])
        return obj
