"""CEM as a learner: the cross-entropy method (:class:`gps_sumo.baselines.cem.CEM`) over the
linear policy class of GPS, one search distribution per condition, initialised at the PD
controller; each sampled parameter vector drives one rollout with its mean action (the
exploration is in parameter space)."""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from gps_sumo.baselines.cem import CEM, CEMConfig
from gps_sumo.envs.controllers import (
    AUTO_INITIAL,
    check_initial_controller,
    initial_policies,
    resolve_initial_controllers,
    set_point,
)
from gps_sumo.envs.pool import EpisodeRunner
from gps_sumo.envs.rollout import ActFn, episode_seed
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.learners.base import (
    Progress,
    RoundResult,
    linear_gaussian_act_for,
    linear_gaussian_payload,
)

if TYPE_CHECKING:
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.run_config import RunConfig

# The exported CEM policy acts with its mean; this tiny covariance only makes it a valid
# linear-Gaussian policy file.
EXPORT_VARIANCE = 1e-6


@dataclass(frozen=True)
class CEMSettings(CEMConfig):
    """The ``cem`` section: :class:`CEMConfig` plus the policy class and the start pairing.
    ``seed`` is the run's."""

    HIDDEN: ClassVar[tuple[str, ...]] = ("seed",)

    # False: one (K, k) for all t (3000 steps, paired starts: junction 18.5 -> 6.5, roundabout
    # 30.8 -> 13.3); True: (K_t, k_t) for every t, ~400 numbers that 4 rollouts per generation
    # barely move (junction -> 10.7, roundabout diverged). Both are the GPS policy class.
    time_varying: bool = False
    paired_starts: bool = True  # a generation's samples share one start (common random numbers)
    # the PD controller the search starts from (its initial mean), one of GPS's initial
    # controllers; "auto" resolves as GPS's gps.initial_controllers: auto does, so both learners
    # start from the same prior (lane_keep_follow where the state holds the front vehicle)
    initial_controller: str = AUTO_INITIAL

    def __post_init__(self) -> None:
        super().__post_init__()
        check_initial_controller("cem.initial_controller", self.initial_controller)


@dataclass(frozen=True)
class CEMParameterisation:
    """Maps CEM's search variable ``z (P,)`` to a linear policy ``u_t = K_t (x - x_c) + k_t``.

    ``theta = theta0 + scale * z`` where ``theta0`` is the PD initialisation in this centred
    form (``x_c = centre (dx,)``, the controller's set point), and the gain on state j moves by
    ``1 / state_scale[j]`` per unit of z, so a unit of ``z`` is a comparable change of the action
    whatever the state's units. ``time_varying`` searches ``(K_t, k_t)`` for every t (the GPS
    policy class); otherwise one ``(K, k)`` (P = du * (dx + 1)).
    """

    template: LinearGaussianPolicy
    centre: np.ndarray
    state_scale: np.ndarray
    time_varying: bool

    @property
    def steps(self) -> int:
        """Number of distinct time steps searched (T or 1)."""
        return self.template.T if self.time_varying else 1

    @property
    def theta0(self) -> np.ndarray:
        """The initial policy's centred parameters ``(P,)``."""
        K = self.template.K
        k_centred = self.template.k + np.einsum("tij,j->ti", K, self.centre)
        n = self.steps
        return np.concatenate([K[:n].ravel(), k_centred[:n].ravel()])

    @property
    def scale(self) -> np.ndarray:
        """Per-parameter step scale ``(P,)``."""
        _, du, dx = self.template.K.shape
        gains = np.broadcast_to(1.0 / self.state_scale, (self.steps, du, dx)).ravel()
        return np.concatenate([gains, np.ones(self.steps * du)])

    def policy(self, z: np.ndarray, variance: float = EXPORT_VARIANCE) -> LinearGaussianPolicy:
        """The policy of search point ``z`` (covariance ``variance * I``)."""
        T, du, dx = self.template.K.shape
        theta = self.theta0 + self.scale * np.asarray(z, dtype=float)
        n = self.steps
        K = np.broadcast_to(theta[: n * du * dx].reshape(n, du, dx), (T, du, dx))
        k_centred = theta[n * du * dx:].reshape(n, du)
        k = np.broadcast_to(k_centred, (T, du)) - np.einsum("tij,j->ti", K, self.centre)
        cov = np.broadcast_to(variance * np.eye(du), (T, du, du))
        return LinearGaussianPolicy(K=np.array(K), k=np.array(k), cov=cov)


class CEMLearner:
    """CEM over the linear policy's ``(K_t, k_t)`` (see :class:`CEMParameterisation`)."""

    Settings = CEMSettings
    evaluate_in_worker = False
    default_steps = 12_000  # a cap: a run without --steps stops once converged
    default_patience = 10  # noisy: its mean policy's cost bounces between rounds
    extra_columns = ("sample_cost", "best_sample_cost", "param_std", "sample_s")

    def __init__(self, env: DrivingEnv, config: RunConfig) -> None:
        self.env = env
        self.seed = config.seed
        settings: CEMSettings = config.settings()
        self.cfg = replace(settings, seed=config.seed)
        self.paired = settings.paired_starts
        layout = env.layout
        self.maps = []
        (kind,) = resolve_initial_controllers((settings.initial_controller,), layout)
        templates = initial_policies(env, config.pd, EXPORT_VARIANCE, kind)
        for c, template in enumerate(templates):
            params = env.cost_params[env.conditions[c].scenario_index]
            self.maps.append(CEMParameterisation(template, set_point(layout, params),
                                                 layout.scales, settings.time_varying))
        self.cems = [CEM(self.cfg, np.zeros(len(m.theta0))) for m in self.maps]
        self.runner = EpisodeRunner(env, config.make_env)

    def act_for(self, condition: int) -> ActFn:
        return self.policy(condition).mean_action

    def metrics_at_start(self) -> dict[str, float]:
        return {}

    def learn_round(self, round_index: int, max_steps: int, progress: Progress) -> RoundResult:
        """One generation per condition (``population`` rollouts each)."""
        t0 = time.perf_counter()
        steps, costs = 0, []
        for c, cem in enumerate(self.cems):
            rng = np.random.default_rng([self.seed, round_index, c, 2])
            population = cem.ask(rng)
            # common random numbers: with paired starts the ranking compares parameters, not
            # the luck of the start (cem.paired_starts; off = a start each)
            jobs = [(self.maps[c].policy(theta).mean_action, c,
                     episode_seed(self.seed, round_index, c, 0 if self.paired else j))
                    for j, theta in enumerate(population)]
            episodes = self.runner.run(jobs, progress)  # the generation, maybe in parallel
            steps += sum(ep.steps for ep in episodes)
            scores = [ep.total_cost for ep in episodes]
            cem.tell(population, np.array(scores))
            costs.extend(scores)
        finite = np.array(costs)[np.isfinite(costs)]
        return RoundResult(steps, {
            "sample_cost": float(np.mean(finite)) if finite.size else float("nan"),
            "best_sample_cost": float(np.min(finite)) if finite.size else float("nan"),
            "param_std": float(np.mean([np.mean(cem.std) for cem in self.cems])),
            "sample_s": time.perf_counter() - t0,
        })

    def policy(self, condition: int) -> LinearGaussianPolicy:
        """The current mean parameters as a policy."""
        return self.maps[condition].policy(self.cems[condition].mean)

    def state_dict(self) -> Any:
        return [cem.state_dict() for cem in self.cems]

    def load_state_dict(self, state: Any) -> None:
        self.cems = [CEM.from_state(self.cfg, s) for s in state]

    def policy_payload(self) -> dict[str, Any]:
        return linear_gaussian_payload([self.policy(c) for c in range(len(self.cems))])

    def close(self) -> None:
        self.runner.close()

    @staticmethod
    def act_for_payload(payload: Mapping[str, Any], env: DrivingEnv) -> Callable[[int], ActFn]:
        return linear_gaussian_act_for(payload, env)
