"""The validated run configuration every stage receives (built by
:func:`gps_sumo.experiment.config.resolve_config`; frozen, picklable)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from gps_sumo.envs.controllers import PDGains
from gps_sumo.sections import check_in, section_dict

if TYPE_CHECKING:
    from gps_sumo.envs.driving_env import DrivingEnv

MIN_TRAINING_STARTS = 10  # eval.episodes: auto: the training evaluation's starts, at least


@dataclass(frozen=True)
class EvalSettings:
    """Evaluation starts: ``episodes`` per condition, reset seeds derived from
    ``(seed, condition, k)`` (:func:`gps_sumo.envs.rollout.evaluation_starts`)."""

    # evaluation starts per condition; "auto": at least MIN_TRAINING_STARTS in all and 2 per
    # condition (with 2 starts, one crash set the cost that drove the stopping rule: #29)
    episodes: int | Literal["auto"] = "auto"
    seed: int = 100_000  # seed the evaluation starts derive from

    def __post_init__(self) -> None:
        if self.episodes != "auto":
            check_in("eval.episodes", self.episodes, 1, 1000)
        check_in("eval.seed", self.seed, 0, 2**31 - 1)  # SUMO's --seed is a C int

    def per_condition(self, num_conditions: int) -> int:
        """Evaluation starts per condition of an env with ``num_conditions`` conditions."""
        if self.episodes != "auto":
            return int(self.episodes)
        return max(2, math.ceil(MIN_TRAINING_STARTS / max(num_conditions, 1)))


@dataclass(frozen=True)
class StopSettings:
    """The convergence rule (:mod:`gps_sumo.experiment.stopping`): stop when no round of the
    last ``patience`` improved the evaluation cost by more than ``rel_tol``; ``patience`` 0: off,
    None (unset): the learner's ``default_patience`` when the run sets no ``steps``, else 0
    (resolved when the config is built)."""

    patience: int | None = None  # rounds without improvement before stopping (0: off)
    rel_tol: float = 0.01  # an improvement is a relative cost drop above this

    def __post_init__(self) -> None:
        if self.patience is not None:
            check_in("stop.patience", self.patience, 0, 10_000)
        check_in("stop.rel_tol", self.rel_tol, 0.0, 1.0)


@dataclass(frozen=True)
class RunConfig:
    """A validated run configuration (build it with :func:`resolve_config`)."""

    algo: str
    scenario: str
    obstacle: bool
    seed: int
    steps: int
    eval: EvalSettings
    pd: PDGains
    stop: StopSettings
    env: tuple[tuple[str, Any], ...]  # scenario.yaml overrides, (dotted key, value)
    learners: tuple[tuple[str, Any], ...]  # (learner name, its Settings), every learner
    # scenario folders that replace ``scenario`` when the env is built: a stored run's copies
    # when its sources changed (gps_sumo.experiment.snapshot); not part of config.yaml
    scenario_paths: tuple[str, ...] = ()

    @property
    def env_overrides(self) -> dict[str, Any]:
        """The scenario overrides as ``{dotted key: value}``."""
        return dict(self.env)

    def settings(self, learner: str | None = None) -> Any:
        """The typed section of ``learner`` (default: this run's ``algo``)."""
        return dict(self.learners)[learner or self.algo]

    @property
    def scenario_label(self) -> str:
        """Scenario name for folders and plots (a path's last component)."""
        return Path(self.scenario).name

    def make_env(self, **kwargs: Any) -> DrivingEnv:
        """The environment this run trains on (validates the scenario and its overrides);
        saved warm-up states (``sim.reset``) come from the run's ``seed`` unless ``bank_seed``
        says otherwise (a held-out evaluation passes its own)."""
        from gps_sumo.envs.driving_env import DrivingEnv

        scenario: str | list[str] = list(self.scenario_paths) or self.scenario  # copies
        kwargs.setdefault("bank_seed", self.seed)
        return DrivingEnv(scenario=scenario, obstacle=self.obstacle,
                          config=self.env_overrides, **kwargs)

    def to_dict(self) -> dict[str, Any]:
        """The YAML tree of ``config.yaml`` (:func:`config_from_dict` reads it back)."""
        return {"algo": self.algo, "scenario": self.scenario, "obstacle": self.obstacle,
                "seed": self.seed, "steps": self.steps, "eval": section_dict(self.eval),
                "stop": section_dict(self.stop),
                "env": self.env_overrides, "pd": section_dict(self.pd),
                **{name: section_dict(s) for name, s in self.learners}}

    def with_steps(self, steps: int) -> RunConfig:
        """The same run with another budget."""
        return replace(self, steps=steps)
