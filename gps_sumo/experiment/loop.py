"""The training loop, one for every learner: run folder, budget, rounds, evaluation, metrics
rows, progress bar, checkpoint / resume and policy export.

Each round (:meth:`gps_sumo.learners.base.Learner.learn_round`) is followed by

1. its evaluation (deterministic actions) on the run's fixed, seeded starts: on the learner's
   env, or, for a learner whose env must not be reset between rounds (``evaluate_in_worker``),
   of the exported payload in a worker process
   (:class:`~gps_sumo.experiment.evaluator.PolicyEvaluator`); those steps are not counted in
   ``env_steps`` and their time is ``eval_s``, not ``wall_s``,
2. the policy export ``policy.npz`` (``{"config", "algo", "env_steps", **policy_payload}``);
   when the round's evaluation cost is the lowest so far (row 0 included), the same again as
   ``policy_best.npz`` with its ``round`` and ``train_eval_cost``; and, each atomically, the
   files of the learner's optional ``export_files(env_steps)``
   (``{file name: bytes}``; GPS: ``global_policy.pt``),
3. an atomic ``checkpoint.npz`` (learner state + loop counters + the rows so far, this
   round's included; from round 1), written before the row, so that every round in
   ``metrics.csv`` has its checkpoint,
4. the round's ``metrics.csv`` row: :data:`BASE_COLUMNS` then the learner's ``extra_columns`` (its
   instance's, which may name per-scenario columns), then, on a multi-scenario env (``mixed``),
   ``cost_<scenario>`` per scenario (:func:`scenario_columns`), also written as TensorBoard
   scalars (:mod:`gps_sumo.experiment.tensorboard`).

The policy and checkpoint files are state files (:mod:`gps_sumo.state_tree`), never pickles. A
full disk, a file too large or a read-only file system is a one-line error naming the file
(:mod:`gps_sumo.safe_write`); no run file is written through a symbolic link.

A learner may capture a round and finish it in the background (``round_saver``; GPS's network
in its worker process, :mod:`gps_sumo.nn.remote`): with ``pipelined`` set, 2-4 of a round are
written after the next round has been learnt (at the latest once training ends, and also when
the next round fails or is interrupted), so that the background work overlaps it; the time
spent waiting for it counts as learning time.

so ``gps-sumo train --resume RUN`` continues where the run stopped; rows after the checkpoint
(an interrupted round) are dropped, and rows missing from ``metrics.csv`` (deleted, emptied) are
rebuilt from the checkpoint, which holds them too. A run killed before its first checkpoint
restarts from step 0 in its folder (saying so). The checkpoint records the run's algorithm, its
config (budget aside) and its env's shape: a resume whose ``config.yaml`` or scenario no longer
matches is a one-line error before anything is rewritten. A process training in a folder holds its
:class:`~gps_sumo.experiment.run_folder.RunLock`: a second ``--resume`` of it is refused.
Row 0 evaluates the initial policy. Rounds are whole (GPS and CEM sample fixed-length episodes
in batches), so a run ends at or after its budget, or earlier once converged
(``config.stop``, :mod:`gps_sumo.experiment.stopping`; a converged run that is resumed stops at
once); the closing stderr line says which and gives the count.
Nothing here knows an algorithm by name: the learner comes from
:data:`gps_sumo.learners.TRAINERS`.
"""

from __future__ import annotations

import contextlib
import functools
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.envs.rollout import EvalSummary, evaluate, evaluation_starts, scenario_costs
from gps_sumo.errors import GpsSumoError
from gps_sumo.experiment.config import RunConfig, load_run_config
from gps_sumo.experiment.evaluator import PolicyEvaluator
from gps_sumo.experiment.metrics import METRICS_FILE, MetricsWriter, read_metrics, write_metrics
from gps_sumo.experiment.progress import Progress
from gps_sumo.experiment.run_folder import (
    BEST_POLICY_FILE,
    CHECKPOINT_FILE,
    COMMAND_FILE,
    POLICY_FILE,
    RunLock,
    _plain,
    atomic_write_bytes,
    create_run_folder,
    save_run_file,
    write_run_files,
)
from gps_sumo.experiment.run_mismatch import (
    LEGACY_CHECKPOINT,
    check_resumable,
    checkpoint_facts,
    env_shape,
)
from gps_sumo.experiment.snapshot import snapshot_scenarios
from gps_sumo.experiment.stopping import converged
from gps_sumo.experiment.tensorboard import ScalarLog, check_tensorboard_root, tensorboard_dir
from gps_sumo.learners import TRAINERS
from gps_sumo.learners.base import Learner, SavedRound

BASE_COLUMNS = ("env_steps", "cost_mean", "cost_std", "wall_s", "round", "success_rate",
                "collision_rate", "offroad_rate", "eval_s", "lane_change_rate", "overtake_rate",
                "red_light_rate", "route_completion", "driving_score")


def make_learner(env: DrivingEnv, config: RunConfig) -> Learner:
    """The learner of ``config.algo`` on ``env``."""
    return TRAINERS[config.algo](env, config)


def start_run(config: RunConfig, out_root: Path, argv: list[str],
              run_dir: Path | None = None, tensorboard: Path | None = None) -> Path:
    """Validate everything, then create the run folder (a new timestamped one under
    ``out_root``, or exactly ``run_dir``, which must not exist yet) and train. Returns it.
    TensorBoard events go into the run folder, or under ``tensorboard`` when given."""
    from gps_sumo.scenario.build import validate_scenario

    check_tensorboard_root(tensorboard)  # a bad --tensorboard leaves no run folder behind
    env = config.make_env()  # scenario/override errors surface before anything is written
    try:
        for spec in env.specs:
            validate_scenario(spec)
        learner = make_learner(env, config)
    except BaseException:
        env.close()
        raise
    if run_dir is None:
        run_dir = create_run_folder(out_root, config.scenario_label, config.algo, config.seed,
                                    config.obstacle)
    else:
        try:
            Path(run_dir).mkdir(parents=True)
        except FileExistsError:
            env.close()
            raise GpsSumoError(f"{run_dir}: already exists (resume it with --resume)") from None
    lock = RunLock(run_dir)
    try:
        write_run_files(run_dir, config.to_dict(), argv)
        snapshot_scenarios(run_dir, env.specs, env.with_obstacle)
    except BaseException:
        lock.release()
        env.close()
        raise
    return _loop(env, learner, config, run_dir, None, lock, tensorboard)


def _columns(config: RunConfig, rows: list[dict[str, float]] | None = None) -> list[str]:
    """The metrics columns of a run: the base, the learner's, then any other keys of ``rows``
    (per-scenario columns) in their order."""
    columns = list(BASE_COLUMNS + tuple(TRAINERS[config.algo].extra_columns))
    return columns + [k for k in (rows[0] if rows else {}) if k not in columns]


def scenario_columns(env: DrivingEnv) -> tuple[str, ...]:
    """``cost_<scenario>`` for each scenario of a multi-scenario env (mixed), else ()."""
    names = env.scenario_names
    return tuple(f"cost_{name}" for name in names) if len(names) > 1 else ()


def _rows_up_to(path: Path, env_steps: int) -> int | None:
    """Rows of ``metrics.csv`` at or before ``env_steps``; None if missing, empty or unreadable."""
    try:
        return int((read_metrics(path)["env_steps"] <= env_steps).sum())
    except GpsSumoError:
        return None


def _resume_state(run_dir: Path, config: RunConfig) -> dict[str, Any] | None:
    """The checkpoint to continue from, checked against ``config`` (one-line error on a
    mismatch); None: restart from step 0 (killed before round 1). Reads only."""
    if not (run_dir / CHECKPOINT_FILE).exists() and not (run_dir / LEGACY_CHECKPOINT).exists():
        rows = _rows_up_to(run_dir / METRICS_FILE, 10**18) or 0
        if rows > 1:
            raise GpsSumoError(f"{run_dir}: no {CHECKPOINT_FILE}, but {METRICS_FILE} records "
                               f"{rows - 1} round(s): cannot resume; start a new run")
        return None
    return check_resumable(run_dir, config)


def _repair_metrics(run_dir: Path, config: RunConfig, state: dict[str, Any] | None) -> None:
    """Make ``metrics.csv`` consistent with the checkpoint: rows rebuilt from it if lost (none:
    the run restarts from step 0 and its rows go)."""
    metrics = run_dir / METRICS_FILE
    if state is None:
        print(f"gps-sumo: {run_dir}: no {CHECKPOINT_FILE} yet (stopped before its first round "
              "ended): restarting the run from step 0 in this folder", file=sys.stderr)
        metrics.unlink(missing_ok=True)
        return
    expected = state["round"] + 1  # row 0 + one per round
    have = _rows_up_to(metrics, state["env_steps"])
    if have is None or have < expected:
        what = "missing, empty or unreadable" if have is None else f"has {have} of {expected} rows"
        if state.get("rows") is None:
            raise GpsSumoError(f"{metrics}: {what}, and {CHECKPOINT_FILE} (an older version) "
                               "does not hold the rows: restore the file or start a new run")
        write_metrics(metrics, _columns(config, state["rows"]), state["rows"])
        print(f"gps-sumo: {metrics}: {what}; rebuilt its {expected} rows from "
              f"{CHECKPOINT_FILE}", file=sys.stderr)


def resume_run(run_dir: Path, steps: int | None = None, tensorboard: Path | None = None) -> Path:
    """Continue an interrupted run from its last checkpoint; ``steps`` raises the budget
    (``config.yaml`` is updated, and ``command.txt`` gains the resume command). Nothing in the
    folder is rewritten before the checkpoint, the config and the env are checked."""
    run_dir = Path(run_dir)
    config = load_run_config(run_dir)
    if steps is not None and steps < config.steps:
        raise GpsSumoError(f"--steps {steps}: below the run's budget {config.steps}; "
                           "a resumed run can only be extended")
    check_tensorboard_root(tensorboard)
    lock = RunLock(run_dir)  # before anything is rewritten: a second resume changes nothing
    env = None
    try:
        state = _resume_state(run_dir, config)
        env = config.make_env()
        if state is not None and "env" in state and state["env"] != env_shape(env):
            raise GpsSumoError(
                f"{run_dir / CHECKPOINT_FILE}: recorded on an env of {state['env']}, the run's "
                f"scenario now gives {env_shape(env)} (its scenario was edited): cannot resume; "
                "restore the scenario or start a new run")
        _repair_metrics(run_dir, config, state)
        if steps is not None:
            config = config.with_steps(int(steps))
            command = (run_dir / COMMAND_FILE).read_text(encoding="utf-8",
                                                          errors="replace").strip()
            write_run_files(run_dir, config.to_dict(), [])
            atomic_write_bytes(run_dir / COMMAND_FILE, (
                f"{command}\ngps-sumo train --resume {run_dir} --steps {steps}\n").encode())
        learner = make_learner(env, config)
    except BaseException:
        if env is not None:
            env.close()
        lock.release()
        raise
    return _loop(env, learner, config, run_dir, state, lock, tensorboard)


def _row(env_steps: int, summary: EvalSummary, wall: float, round_index: int, eval_s: float,
         extra: dict[str, float], columns: tuple[str, ...]) -> dict[str, float]:
    row = {"env_steps": env_steps, "cost_mean": summary.cost_mean, "cost_std": summary.cost_std,
           "wall_s": wall, "round": round_index, "success_rate": summary.success_rate,
           "collision_rate": summary.collision_rate, "offroad_rate": summary.offroad_rate,
           "eval_s": eval_s, "lane_change_rate": summary.lane_change_rate,
           "overtake_rate": summary.overtake_rate, "red_light_rate": summary.red_light_rate,
           "route_completion": summary.route_completion,
           "driving_score": summary.driving_score}
    row.update({c: extra.get(c, float("nan")) for c in columns})
    return row


def _loop(env: DrivingEnv, learner: Learner, config: RunConfig, run_dir: Path,
          state: dict[str, Any] | None, lock: RunLock, tensorboard: Path | None) -> Path:
    budget = config.steps
    per_scenario = scenario_columns(env)
    extra = tuple(learner.extra_columns) + per_scenario
    env_steps, round_index, wall, last_start = 0, 0, 0.0, 0
    rows: list[dict[str, float]] | None = []
    evaluator: PolicyEvaluator | None = None
    writer: MetricsWriter | None = None
    progress: Progress | None = None
    final = None
    scalars: ScalarLog | None = None
    try:
        if state is not None:
            try:
                learner.load_state_dict(state["trainer"])
            except (KeyError, TypeError, ValueError, IndexError, AttributeError) as exc:
                raise GpsSumoError(f"{run_dir / CHECKPOINT_FILE}: its learner state does not "
                                   f"fit a {config.algo} learner of this run ({type(exc).__name__}"
                                   f": {str(exc).splitlines()[0] if str(exc) else ''})") from None
            env_steps, round_index, wall = state["env_steps"], state["round"], state["wall_s"]
            rows = None if state.get("rows") is None else list(state["rows"])
        if learner.evaluate_in_worker:
            evaluator = PolicyEvaluator(config, type(learner))
        starts = evaluation_starts(env.num_conditions,
                                   config.eval.per_condition(env.num_conditions), config.eval.seed)
        runner = getattr(learner, "runner", None)  # its episode pool, if it has one
        pipelined = bool(getattr(learner, "pipelined", False))
        facts = checkpoint_facts(config, env)
        writer = MetricsWriter(run_dir / METRICS_FILE, list(BASE_COLUMNS + extra))
        scalars = ScalarLog(tensorboard_dir(run_dir, tensorboard),
                            purge_after=None if state is None else env_steps)

        def saver() -> Callable[[], SavedRound]:
            """The round just learnt, captured now; its SavedRound once the learner is done."""
            round_saver = getattr(learner, "round_saver", None)
            if round_saver is not None:
                return round_saver(env_steps)
            export_files = getattr(learner, "export_files", None)
            saved = SavedRound({}, learner.policy_payload(),
                               {} if export_files is None else export_files(env_steps),
                               learner.state_dict())
            return lambda: saved

        def evaluate_round(finish: Callable[[], SavedRound]) -> tuple[EvalSummary, float]:
            t0 = time.perf_counter()
            if evaluator is not None:  # a learner evaluated from its payload is not pipelined
                summary = evaluator.evaluate(policy_file(finish().payload, env_steps))
            else:
                summary, _ = evaluate(env, learner.act_for, starts, runner)
            return summary, time.perf_counter() - t0

        def policy_file(payload: dict[str, Any], steps: int) -> dict[str, Any]:
            return {"config": _plain(config.to_dict(), ""), "algo": config.algo,
                    "env_steps": steps, **payload}

        def record(row: dict[str, float]) -> None:
            writer.write(row)
            scalars.write(row)
            if rows is not None:
                rows.append(row)

        def save(finish: Callable[[], SavedRound], steps: int, done: int, round_wall: float,
                 summary: EvalSummary, eval_s: float, metrics: dict[str, float]) -> float:
            """Write a round: its policy files, metrics row and checkpoint; returns the seconds
            spent waiting for the learner's background work (learning time)."""
            nonlocal best_cost
            t0 = time.perf_counter()
            saved = finish()
            waited = time.perf_counter() - t0 if pipelined and done > 0 else 0.0
            exported = policy_file(saved.payload, steps)
            save_run_file(run_dir, POLICY_FILE, exported)
            if summary.cost_mean < best_cost:  # the best round so far (NaN never is)
                best_cost = summary.cost_mean
                save_run_file(run_dir, BEST_POLICY_FILE, {
                    **exported, "round": done, "train_eval_cost": summary.cost_mean})
            for name, data in saved.files.items():
                atomic_write_bytes(run_dir / name, data)
            row = _row(steps, summary, round_wall + waited, done, eval_s,
                       {**metrics, **saved.metrics, **scenario_costs(env, summary)}, extra)
            if done > 0:  # the checkpoint first: every row in metrics.csv has its checkpoint
                save_run_file(run_dir, CHECKPOINT_FILE, {
                    **facts, "trainer": saved.state, "env_steps": steps, "round": done,
                    "wall_s": round_wall + waited, "rows": None if rows is None else [*rows, row]})
            record(row)
            return waited

        best_cost = math.inf  # the lowest training-evaluation cost written so far
        if state is None:
            finish = saver()
            summary, eval_s = evaluate_round(finish)
            save(finish, 0, 0, 0.0, summary, eval_s, learner.metrics_at_start())
        else:
            writer.truncate_after(env_steps)
        costs = ([float(r["cost_mean"]) for r in rows] if rows is not None
                 else list(read_metrics(run_dir / METRICS_FILE)["cost_mean"]))
        best_cost = min((c for c in costs if math.isfinite(c)), default=math.inf)
        stop = converged(costs, config.stop.patience, config.stop.rel_tol)
        progress = Progress(budget, env_steps, f"{config.algo} {config.scenario_label}")
        pending: Callable[[], float] | None = None  # a pipelined round's save, not done yet

        while env_steps < budget and stop is None:
            t0 = time.perf_counter()
            last_start = env_steps
            try:
                result = learner.learn_round(round_index, budget - env_steps, progress.steps)
            except BaseException:  # Ctrl-C, a failure: the round before is whole, keep it
                if pending is not None:
                    with contextlib.suppress(Exception):  # e.g. the learner's worker is gone
                        pending()
                raise
            round_index += 1
            env_steps += result.env_steps
            wall += time.perf_counter() - t0 - result.eval_seconds  # learning time only
            finish = saver()
            if pending is not None:  # the previous round's background work overlapped this one
                wall += pending()
            summary, eval_s = evaluate_round(finish)
            pending = functools.partial(save, finish, env_steps, round_index, wall, summary,
                                        eval_s, result.metrics)
            if not pipelined:
                wall += pending()
                pending = None
            costs.append(summary.cost_mean)
            stop = converged(costs, config.stop.patience, config.stop.rel_tol)
            progress.round_done(env_steps, round_index, summary.cost_mean)
        if pending is not None:
            wall += pending()
        if stop is not None and env_steps < budget:
            final = (f"done: {env_steps} env steps in {round_index} rounds, stopped before the "
                     f"budget {budget}: {stop}")
        else:
            final = (f"done: {env_steps} env steps in {round_index} rounds, stopped at the "
                     f"budget {budget} (a round is never cut short, the last one started at "
                     f"{last_start})" + ("" if stop is None else f"; also {stop}"))
    finally:
        if progress is not None:
            progress.close(final)
        if evaluator is not None:
            evaluator.close()
        if writer is not None:
            writer.close()
        if scalars is not None:
            scalars.close()
        learner.close()
        env.close()
        lock.release()
    return run_dir
