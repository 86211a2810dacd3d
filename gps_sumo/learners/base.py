"""The learner protocol: what the training loop (:mod:`gps_sumo.experiment.loop`) drives.

A learner learns in *rounds* (a GPS iteration, a CEM generation, ``sac.eval_every`` SAC steps).
The loop owns everything around a round: the budget, evaluation of the policy on fixed starts,
the ``metrics.csv`` row, the progress bar, the checkpoint and resume, and the policy file. A
learner only learns, reports what a round used, and saves / restores its own state.

A new learner is one module in :mod:`gps_sumo.learners` implementing :class:`Learner` plus one
line in :data:`gps_sumo.learners.TRAINERS`; its config section is its ``Settings`` dataclass
(every field a key of the section, see :mod:`gps_sumo.sections`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, Protocol

from gps_sumo.errors import GpsSumoError

if TYPE_CHECKING:
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.envs.rollout import ActFn
    from gps_sumo.gps.policy import LinearGaussianPolicy

Progress = Callable[[int], None]  # called with the env steps taken since the last call


@dataclass(frozen=True)
class RoundResult:
    """What one learning round used and measured: ``env_steps`` taken, the learner's own
    ``metrics`` (its ``extra_columns``), and ``eval_seconds`` spent inside the round on
    evaluations of its own (not learning time)."""

    env_steps: int
    metrics: dict[str, float]
    eval_seconds: float = 0.0


@dataclass(frozen=True)
class SavedRound:
    """What the loop writes for a round once the learner's work on it is done: the learner's
    metrics that came last (extra columns), the policy payload (``policy.npz``), the files of
    ``export_files`` and the state for ``checkpoint.npz``."""

    metrics: dict[str, float]
    payload: dict[str, Any]
    files: dict[str, bytes]
    state: Any


class Learner(Protocol):
    """One learning algorithm. Construct with ``cls(env, config)``; the env is the loop's (one
    SUMO simulation per process) and is closed by the loop."""

    Settings: ClassVar[type]  # frozen dataclass: the learner's config section
    # False: the loop evaluates act_for() on the learner's own env between rounds. True: the
    # env must not be reset behind the learner's back (SB3 keeps the running episode), so the
    # loop evaluates the exported payload in a worker process with its own SUMO.
    evaluate_in_worker: ClassVar[bool]
    default_steps: ClassVar[int]  # env-step budget when the run sets none
    # Optional: ``default_patience`` (int, 0 when absent): a run that sets no budget stops once
    # converged, no round better by over 1% in this many (gps_sumo.experiment.stopping), so
    # default_steps is then a cap; an explicit budget is used in full unless stop.patience.
    # Optional: ``export_files(env_steps) -> {file name: bytes}``: files the loop writes into the
    # run folder (atomically) beside policy.npz every time it saves the policy (GPS: the global
    # network as a plain torch file, gps_sumo.nn.global_policy.load_global_policy reads it).
    # Optional: ``round_saver(env_steps) -> finish``, called right after each round: it captures
    # the round (the learner may move on), and ``finish() -> SavedRound`` blocks until the
    # round's background work is done (GPS's network in its worker process). With
    # ``pipelined = True`` the loop calls ``finish`` only after the next round, so that work
    # overlaps it. Without round_saver the loop saves policy_payload(), export_files() and
    # state_dict() at once.
    # Optional: a ``runner`` attribute with ``run(jobs)`` (gps_sumo/envs/pool.py) makes the loop
    # run the evaluation episodes through it too (its act_for must then return picklables).
    extra_columns: ClassVar[tuple[str, ...]]  # metrics.csv columns after the loop's own

    def learn_round(self, round_index: int, max_steps: int, progress: Progress) -> RoundResult:
        """Learn for one round of at most about ``max_steps`` env steps (the budget left; a
        round of fixed-length episodes may overshoot it)."""
        ...

    def act_for(self, condition: int) -> ActFn:
        """The deterministic action of the current policy for ``condition``."""
        ...

    def metrics_at_start(self) -> dict[str, float]:
        """The learner's own metrics before any learning (row 0; missing columns are NaN)."""
        ...

    def policy_payload(self) -> dict[str, Any]:
        """The deployable policy as a state tree (plain data and arrays,
        :mod:`gps_sumo.state_tree`: ``policy.npz``; evaluated by the
        loop through :meth:`act_for_payload` after every round)."""
        ...

    def state_dict(self) -> Any:
        """Everything needed to continue exactly: a state tree (plain data, arrays and the
        types registered with :mod:`gps_sumo.state_tree`; never pickled)."""
        ...

    def load_state_dict(self, state: Any) -> None:
        """Inverse of :meth:`state_dict`."""
        ...

    def close(self) -> None:
        """Release what the learner holds besides the env (idempotent)."""
        ...

    @staticmethod
    def act_for_payload(payload: Mapping[str, Any], env: DrivingEnv) -> Callable[[int], ActFn]:
        """``act_for(condition) -> act(t, x_raw) -> u`` of a :meth:`policy_payload` on ``env``."""
        ...


def linear_gaussian_payload(policies: list[LinearGaussianPolicy]) -> dict[str, Any]:
    """Payload of one time-varying linear-Gaussian policy per condition (GPS, CEM)."""
    return {"kind": "linear_gaussian", "policies": [p.to_arrays() for p in policies]}


def linear_gaussian_act_for(payload: Mapping[str, Any], env: DrivingEnv
                            ) -> Callable[[int], ActFn]:
    """Mean actions ``u_t = K_t x + k_t`` of a :func:`linear_gaussian_payload`, checked against
    the env (one policy per condition, long enough for its horizon, the env's state size)."""
    from gps_sumo.gps.policy import LinearGaussianPolicy

    try:
        policies = [LinearGaussianPolicy.from_arrays(a) for a in payload["policies"]]
    except (KeyError, TypeError, ValueError) as exc:
        raise GpsSumoError(f"policy file: bad linear-Gaussian policies ({exc})") from None
    if len(policies) != env.num_conditions:
        raise GpsSumoError(f"policy file: {len(policies)} policies for "
                           f"{env.num_conditions} conditions")
    dx = env.observation_space.shape[0]
    for c, p in enumerate(policies):
        if env.horizon(c) > p.T or p.dx != dx:
            raise GpsSumoError(f"policy file: policy {c} (T={p.T}, dx={p.dx}) does not fit the "
                               f"env (horizon {env.horizon(c)}, dx={dx})")
    return lambda condition: policies[condition].mean_action
