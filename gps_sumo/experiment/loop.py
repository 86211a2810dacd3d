"""The training loop, one for every learner: run folder, budget, rounds, evaluation, metrics
rows, progress bar, checkpoint / resume and policy export.

Each round (:meth:`gps_sumo.learners.base.Learner.learn_round`) is followed by

1. the policy export ``policy.pkl`` (``{"config", "algo", "env_steps", **policy_payload}``),
2. its evaluation (deterministic actions) on the run's fixed, seeded starts: on the learner's
   env, or, for a learner whose env must not be reset between rounds (``evaluate_in_worker``),
   of the exported payload in a worker process
   (:class:`~gps_sumo.experiment.evaluator.PolicyEvaluator`); those steps are not counted in
   ``env_steps`` and their time is ``eval_s``, not ``wall_s``,
3. a ``metrics.csv`` row: :data:`BASE_COLUMNS` then the learner's ``extra_columns``,
4. an atomic ``checkpoint.pkl`` (learner state + loop counters),

so ``gps-sumo train --resume RUN`` continues where the run stopped; rows after the checkpoint
(an interrupted round) are dropped. Row 0 evaluates the initial policy. Nothing here knows an
algorithm by name: the learner comes from :data:`gps_sumo.learners.TRAINERS`.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any

from tqdm import tqdm

from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.envs.rollout import EvalSummary, evaluate, evaluation_starts
from gps_sumo.errors import GpsSumoError
from gps_sumo.experiment.config import RunConfig, load_run_config
from gps_sumo.experiment.evaluator import PolicyEvaluator
from gps_sumo.experiment.metrics import METRICS_FILE, MetricsWriter
from gps_sumo.experiment.run_folder import (
    COMMAND_FILE,
    POLICY_FILE,
    atomic_pickle,
    create_run_folder,
    load_pickle,
    write_run_files,
)
from gps_sumo.learners import TRAINERS
from gps_sumo.learners.base import Learner

CHECKPOINT_FILE = "checkpoint.pkl"
BASE_COLUMNS = ("env_steps", "cost_mean", "cost_std", "wall_s", "round", "success_rate",
                "collision_rate", "offroad_rate", "eval_s")


def make_learner(env: DrivingEnv, config: RunConfig) -> Learner:
    """The learner of ``config.algo`` on ``env``."""
    return TRAINERS[config.algo](env, config)


def start_run(config: RunConfig, out_root: Path, argv: list[str]) -> Path:
    """Validate everything, then create the run folder and train. Returns the run folder."""
    from gps_sumo.scenario.build import validate_scenario

    env = config.make_env()  # scenario/override errors surface before anything is written
    try:
        for spec in env.specs:
            validate_scenario(spec)
        learner = make_learner(env, config)
    except BaseException:
        env.close()
        raise
    run_dir = create_run_folder(out_root, config.scenario_label, config.algo, config.seed,
                                config.obstacle)
    write_run_files(run_dir, config.to_dict(), argv)
    return _loop(env, learner, config, run_dir, state=None)


def resume_run(run_dir: Path, steps: int | None = None) -> Path:
    """Continue an interrupted run from its last checkpoint; ``steps`` raises the budget
    (``config.yaml`` is updated, and ``command.txt`` gains the resume command)."""
    run_dir = Path(run_dir)
    config = load_run_config(run_dir)
    # read before anything is rewritten, so a failed resume leaves the run as it was
    if not (run_dir / CHECKPOINT_FILE).is_file():
        raise GpsSumoError(f"{run_dir}: no checkpoint to resume from (missing {CHECKPOINT_FILE})")
    state = load_pickle(run_dir / CHECKPOINT_FILE)
    if not isinstance(state, dict) or not {"trainer", "env_steps", "round", "wall_s"} <= set(state):
        raise GpsSumoError(f"{run_dir / CHECKPOINT_FILE}: not a checkpoint of this version")
    if steps is not None:
        if steps < config.steps:
            raise GpsSumoError(f"--steps {steps}: below the run's budget {config.steps}; "
                               "a resumed run can only be extended")
        config = config.with_steps(int(steps))
        command = (run_dir / COMMAND_FILE).read_text().strip()
        write_run_files(run_dir, config.to_dict(), [])
        (run_dir / COMMAND_FILE).write_text(f"{command}\ngps-sumo train --resume {run_dir} "
                                            f"--steps {steps}\n")
    env = config.make_env()
    try:
        learner = make_learner(env, config)
    except BaseException:
        env.close()
        raise
    return _loop(env, learner, config, run_dir, state=state)


def _row(env_steps: int, summary: EvalSummary, wall: float, round_index: int, eval_s: float,
         extra: dict[str, float], columns: tuple[str, ...]) -> dict[str, float]:
    row = {"env_steps": env_steps, "cost_mean": summary.cost_mean, "cost_std": summary.cost_std,
           "wall_s": wall, "round": round_index, "success_rate": summary.success_rate,
           "collision_rate": summary.collision_rate, "offroad_rate": summary.offroad_rate,
           "eval_s": eval_s}
    row.update({c: extra.get(c, float("nan")) for c in columns})
    return row


def _loop(env: DrivingEnv, learner: Learner, config: RunConfig, run_dir: Path,
          state: dict[str, Any] | None) -> Path:
    budget = config.steps
    extra = tuple(learner.extra_columns)
    env_steps, round_index, wall = 0, 0, 0.0
    evaluator: PolicyEvaluator | None = None
    writer: MetricsWriter | None = None
    bar: Any = None
    try:
        if state is not None:
            learner.load_state_dict(state["trainer"])
            env_steps, round_index, wall = state["env_steps"], state["round"], state["wall_s"]
        if learner.evaluate_in_worker:
            evaluator = PolicyEvaluator(config, type(learner))
        starts = evaluation_starts(env.num_conditions, config.eval.episodes, config.eval.seed)
        runner = getattr(learner, "runner", None)  # its episode pool, if it has one
        writer = MetricsWriter(run_dir / METRICS_FILE, list(BASE_COLUMNS + extra))

        def export_and_evaluate() -> tuple[EvalSummary, float]:
            payload = {"config": config.to_dict(), "algo": config.algo, "env_steps": env_steps,
                       **learner.policy_payload()}
            atomic_pickle(run_dir / POLICY_FILE, payload)
            t0 = time.perf_counter()
            if evaluator is not None:
                summary = evaluator.evaluate(payload)
            else:
                summary, _ = evaluate(env, learner.act_for, starts, runner)
            return summary, time.perf_counter() - t0

        if state is None:
            summary, eval_s = export_and_evaluate()
            writer.write(_row(0, summary, 0.0, 0, eval_s, learner.metrics_at_start(), extra))
        else:
            writer.truncate_after(env_steps)
        bar = tqdm(total=budget, initial=min(env_steps, budget), unit="step", file=sys.stderr,
                   desc=f"{config.algo} {config.scenario_label}", dynamic_ncols=True,
                   disable=None)

        def progress(steps: int) -> None:
            bar.update(max(0, min(steps, budget - bar.n)))

        while env_steps < budget:
            t0 = time.perf_counter()
            result = learner.learn_round(round_index, budget - env_steps, progress)
            round_index += 1
            env_steps += result.env_steps
            wall += time.perf_counter() - t0 - result.eval_seconds  # learning time only
            summary, eval_s = export_and_evaluate()
            writer.write(_row(env_steps, summary, wall, round_index, eval_s, result.metrics,
                              extra))
            atomic_pickle(run_dir / CHECKPOINT_FILE, {"trainer": learner.state_dict(),
                                                      "env_steps": env_steps,
                                                      "round": round_index, "wall_s": wall})
            bar.update(min(env_steps, budget) - bar.n)
            bar.set_postfix(round=round_index, cost=f"{summary.cost_mean:.1f}")
    finally:
        if bar is not None:
            bar.close()
        if evaluator is not None:
            evaluator.close()
        if writer is not None:
            writer.close()
        learner.close()
        env.close()
    return run_dir
