"""``gps-sumo``: train, evaluate, plot, oracle, build-nets, new-scenario, cut-scenario, generate,
replay, migrate.

Thin: parses flags, calls :mod:`gps_sumo.experiment`, and turns user errors
(:class:`gps_sumo.errors.GpsSumoError`) into one line on stderr with exit code 2.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import sys
from pathlib import Path
from typing import NoReturn

from gps_sumo.errors import USER_ERROR_EXIT_CODE, GpsSumoError


def _add_train(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("train", help="train a learner; prints the run folder last")
    p.add_argument("--algo", help="the learner: a name in gps_sumo.learners.TRAINERS "
                   "(default: the config's algo)")
    p.add_argument("--scenario", help="straight | junction | roundabout | mixed | mixed_all "
                   "(the three without and with the obstacle) | PATH: a scenario folder, or a "
                   "task set (a folder with tasks.yaml)")
    p.add_argument("--obstacle", action="store_true", default=None,
                   help="the front-vehicle variant")
    p.add_argument("--seed", type=int, help="seeds SUMO, numpy and torch (default 0)")
    p.add_argument("--steps", type=int, help="env-step budget for learning, used in full "
                   "(default: the learner's cap, GPS 6000, CEM 12000, SAC 100000; GPS and CEM "
                   "then stop once converged, see stop.patience)")
    p.add_argument("--out", type=Path, default=Path("runs"), help="root of run folders (runs/)")
    p.add_argument("--config", type=Path, help="YAML run configuration")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config key, e.g. pd.k_dy=0.4 or env.sim.horizon=40")
    p.add_argument("--resume", type=Path, metavar="RUN", help="continue an interrupted run")
    p.add_argument("--plot", action="store_true", help="write learning_curve.png into the run")
    p.add_argument("--tensorboard", type=Path, metavar="DIR",
                   help="TensorBoard events under DIR/<scenario>/<algo>/<run> (default: "
                        "RUN/tensorboard)")
    p.add_argument("--workers", type=int, metavar="N",
                   help="processes sampling episodes, for learners that sample in batches "
                   "(default: $GPS_SUMO_WORKERS, else the cores capped by the conditions; "
                   "results do not depend on it)")


def _add_zero_shot(p: argparse.ArgumentParser) -> None:
    p.add_argument("--scenario", help="drive the run's network (GPS: --policy global; a SAC "
                   "run's own policy) on this scenario instead (a built-in name or a folder; "
                   "zero-shot, features matched by name, those the road lacks at their 'none' "
                   "values)")
    p.add_argument("--obstacle", action="store_true",
                   help="with --scenario: its front-vehicle variant")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                   help="with --scenario: a scenario override, e.g. sim.horizon=40")


def _add_others(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("eval", help="evaluate a run's saved policy on held-out starts (JSON)")
    p.add_argument("run", type=Path)
    p.add_argument("--episodes", type=int, default=None,
                   help="episodes per condition (default: at least 100 per scenario, so that a "
                        "rate of a few percent shows; rates come with 95%% Wilson intervals)")
    p.add_argument("--seed", type=int, default=None,
                   help="seed of the held-out starts (default 7000000: never a training start)")
    p.add_argument("--policy", choices=("local", "best", "global"), default="local",
                   help="local: the per-condition controllers of policy.npz, the last round's "
                   "(default); best: policy_best.npz, the round with the lowest training-"
                   "evaluation cost (its round is in the JSON); global: GPS's network "
                   "global_policy.pt")
    p.add_argument("--video", type=Path, metavar="DIR",
                   help="record every episode as an MP4 into DIR (the 'video' extra)")
    _add_zero_shot(p)

    p = sub.add_parser("plot", help="learning curves of runs (PNG + CSV)")
    p.add_argument("paths", type=Path, nargs="+", metavar="RUN_OR_DIR")
    p.add_argument("-o", "--output", type=Path, default=Path("learning_curves.png"))
    p.add_argument("--stat", choices=("iqm", "mean"), default="iqm")
    p.add_argument("--yscale", choices=("linear", "symlog", "log"), default="linear")

    p = sub.add_parser("oracle", help="iLQR cost on the exact ego model (no background "
                       "traffic; with --obstacle the scripted obstacle is in the model)")
    p.add_argument("--scenario", default="straight")
    p.add_argument("--obstacle", action="store_true", help="the obstacle variant")
    p.add_argument("--episodes", type=int, default=2,
                   help="starts per condition (as eval.episodes)")
    p.add_argument("--seed", type=int, default=None,
                   help="seed of the starts (default 7000000, gps-sumo eval's held-out starts; "
                        "100000 is training's own evaluation, eval.seed)")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                   help="scenario override, e.g. sim.horizon=40")

    p = sub.add_parser("sweep", help="many training runs from a sweep file (grid or list), on "
                       "a local process pool or Ray; re-running skips finished runs and "
                       "resumes interrupted ones")
    p.add_argument("file", type=Path, metavar="SWEEP.yaml")
    p.add_argument("--workers", type=int, default=2, help="runs at once (2)")
    p.add_argument("--backend", choices=("local", "ray"), default="local")
    p.add_argument("--address", help="Ray cluster address (default: a local Ray)")
    p.add_argument("--out", type=Path, help="root of the run folders (default: the file's out)")

    p = sub.add_parser("build-nets", help="build and validate a scenario folder, or every "
                       "scenario folder under DIR (default: the built-ins)")
    p.add_argument("dir", type=Path, nargs="?", default=None)

    p = sub.add_parser("new-scenario", help="write a new scenario folder: a built-in's XML "
                       "and a commented scenario.yaml listing every key")
    p.add_argument("folder", type=Path)
    p.add_argument("--from", dest="base", default="straight",
                   help="the built-in to start from (straight, junction, roundabout, ...), "
                   "or ingolstadt: a real network from the SUMO wheel with generated demand "
                   "(docs/tutorials/city_network.md)")

    p = sub.add_parser("generate", help="write N procedural scenario folders (curves, junctions, "
                       "signalised junctions, roundabouts) and their tasks.yaml: a task set, "
                       "reproducible from the seed")
    p.add_argument("out", type=Path, help="the new folder (new or empty)")
    p.add_argument("--count", type=int, default=10, help="roads (default 10)")
    p.add_argument("--seed", type=int, default=0, help="road i comes from (seed, i) alone")
    p.add_argument("--kinds", nargs="+", default=None, metavar="KIND",
                   help="curve junction signal roundabout left_turn (default: the first "
                   "four)")
    p.add_argument("--obstacle-fraction", type=float, default=None, metavar="F",
                   help="give each road the slow front vehicle with probability F, fixed in "
                   "tasks.yaml (default: none fixed; --obstacle at train time decides)")

    p = sub.add_parser("cut-scenario", help="write a scenario cut down to a corridor around "
                       "the ego's route (netconvert + SUMO's cutRoutes.py): faster steps on a "
                       "large city")
    p.add_argument("source", help="a built-in name or a scenario folder")
    p.add_argument("out", type=Path, help="the new scenario folder (new or empty)")
    p.add_argument("--margin", type=float, default=200.0,
                   help="metres kept around the route's bounding box (default 200)")

    p = sub.add_parser("replay", help="replay a run's policy in sumo-gui, record it, or "
                       "screenshot it")
    p.add_argument("run", type=Path)
    p.add_argument("--condition", type=int, default=0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--fcd", type=Path, help="record an FCD trace to this file instead of a GUI")
    p.add_argument("--policy", choices=("local", "best", "global"), default="local",
                   help="local: policy.npz's controllers, the last round's (default); best: "
                   "policy_best.npz, the best round's; global: global_policy.pt")
    p.add_argument("--record", action="store_true",
                   help="record every evaluation episode into RUN/replay/episode<K>/ "
                   "(self-contained: sumo-gui -c RUN/replay/episode<K>/replay.sumocfg)")
    p.add_argument("--episode", type=int, metavar="K",
                   help="play recording K in sumo-gui (recorded first if missing)")
    p.add_argument("--screenshot", type=Path, metavar="PNG",
                   help="render one frame of recording K (default 0) headless and exit")
    p.add_argument("--at", type=float, metavar="SECONDS",
                   help="with --screenshot: seconds after the ego's insertion (default: mid)")
    _add_zero_shot(p)

    p = sub.add_parser("migrate", help="convert a run folder of the old format (policy.pkl, "
                       "checkpoint.pkl) once; it unpickles them, so only for folders you trust")
    p.add_argument("run", type=Path)
    p.add_argument("--trust-pickles", action="store_true",
                   help="required: you trust this run folder's pickle files (unpickling a file "
                   "runs any code it holds)")


class _OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, as every other bad input's: ``gps-sumo
    train: error: argument --seed: invalid int value: 'abc' (see gps-sumo train --help)``, exit
    code 2 (argparse's own prints the whole usage first)."""

    def error(self, message: str) -> NoReturn:
        self.exit(USER_ERROR_EXIT_CODE,
                  f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``gps-sumo``."""
    parser = _OneLineParser(prog="gps-sumo", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_OneLineParser)
    _add_train(sub)
    _add_others(sub)
    for p in sub.choices.values():
        p.add_argument("--threads", type=int, default=None, metavar="N",
                       help="BLAS/torch threads per process (default: $GPS_SUMO_THREADS, else 1;"
                       " results do not depend on it)")
    return parser


def _train(args: argparse.Namespace, argv: list[str]) -> int:
    if args.resume is None:
        from gps_sumo.head_start import head_start

        head_start(args.algo)  # before the imports below, which it overlaps
    from gps_sumo.envs import pool
    from gps_sumo.experiment.config import load_config_file, parse_set, resolve_config
    from gps_sumo.experiment.loop import resume_run, start_run

    if args.workers is not None:  # a process setting, like --threads: learners read it
        os.environ[pool.ENV_VAR] = str(pool.worker_count(1, args.workers))
    if args.resume is not None:
        ignored = [flag for flag in ("algo", "scenario", "obstacle", "seed", "config")
                   if getattr(args, flag) is not None] + (["set"] if args.sets else [])
        if ignored:
            raise GpsSumoError(f"--resume continues the run's own config.yaml; drop "
                               f"{', '.join('--' + f for f in ignored)} (only --steps may raise "
                               "the budget)")
        run_dir = resume_run(args.resume, args.steps, tensorboard=args.tensorboard)
    else:
        file_config = load_config_file(args.config) if args.config else None
        overrides = parse_set(args.sets)
        for key in ("algo", "scenario", "obstacle", "seed", "steps"):
            value = getattr(args, key)
            if value is not None:
                overrides[key] = value
        config = resolve_config(file_config, overrides, file_name=str(args.config or ""))
        run_dir = start_run(config, args.out, ["gps-sumo", *argv], tensorboard=args.tensorboard)
    if args.plot:
        from gps_sumo.experiment.plot import discover_runs, plot_learning_curves

        png = run_dir / "learning_curve.png"
        plot_learning_curves(discover_runs([run_dir]), png, stat="mean",
                             references=_oracle_reference(run_dir))
        print(f"plot: {png}", file=sys.stderr)
    print(run_dir)
    return 0


def _oracle_reference(run_dir: Path) -> dict[str, dict[str, float]]:
    """``{panel: {"oracle (iLQR, exact model)": cost}}`` for a no-obstacle run, else ``{}``."""
    from gps_sumo.experiment.config import load_run_config
    from gps_sumo.experiment.oracle import run_oracle_costs

    config = load_run_config(run_dir)
    if config.obstacle:
        return {}
    result = run_oracle_costs(config)
    return {config.scenario_label: {"oracle (iLQR, exact model)": result.cost_mean}}


def _eval(args: argparse.Namespace) -> int:
    from gps_sumo.experiment.config import parse_set
    from gps_sumo.experiment.evaluate import HELD_OUT_SEED, evaluate_run

    seed = HELD_OUT_SEED if args.seed is None else args.seed
    print(json.dumps(evaluate_run(args.run, args.episodes, seed, video=args.video,
                                  policy=args.policy, scenario=args.scenario,
                                  obstacle=args.obstacle, overrides=parse_set(args.sets)),
                     indent=2))
    return 0


def _plot(args: argparse.Namespace) -> int:
    from gps_sumo.experiment.plot import discover_runs, plot_learning_curves

    skipped: list[str] = []  # a bad run is left out and reported, the others are plotted
    csv = plot_learning_curves(discover_runs(args.paths, skipped), args.output, stat=args.stat,
                               yscale=args.yscale)
    print(args.output)
    print(csv)
    for problem in skipped:
        print(f"gps-sumo: skipped a run: {problem}", file=sys.stderr)
    if skipped:
        print(f"gps-sumo: plot: {len(skipped)} run(s) skipped (listed above)", file=sys.stderr)
    return 1 if skipped else 0


def _oracle(args: argparse.Namespace) -> int:
    from gps_sumo.envs.controllers import PDGains
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.errors import check_in
    from gps_sumo.experiment.config import MAX_SEED, parse_set
    from gps_sumo.experiment.evaluate import HELD_OUT_SEED
    from gps_sumo.experiment.oracle import oracle_costs, oracle_models

    seed = HELD_OUT_SEED if args.seed is None else args.seed
    if args.episodes < 1:
        raise GpsSumoError(f"--episodes: must be >= 1, got {args.episodes}")
    check_in("--seed", seed, 0, MAX_SEED)  # the starts' seeds and SUMO's (a C int)
    # bank_seed: the saved warm-ups (sim.reset) eval draws these starts from, the same phases
    env = DrivingEnv(scenario=args.scenario, obstacle=args.obstacle,
                     config=parse_set(args.sets), bank_seed=seed)
    try:
        result = oracle_costs(env, args.episodes, seed, PDGains())
        models = oracle_models(env)
    finally:
        env.close()
    print(json.dumps({"scenario": args.scenario, "obstacle": args.obstacle, "eval_seed": seed,
                      "episodes_per_condition": args.episodes,
                      "model": "the exact ego model without the background traffic (with the "
                               "scripted obstacle when there is one, and the schedule of "
                               "fixed-time traffic lights): a lower bound only where the "
                               "traffic does not constrain the ego ('bound')",
                      "models": models, **result.as_dict()}, indent=2))
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from gps_sumo.experiment.sweep import run_sweep

    outcomes = run_sweep(args.file, args.workers, args.backend, args.address, args.out)
    for outcome in outcomes:
        if outcome.status != "failed":
            print(outcome.job.run_dir)
    return 1 if any(o.status == "failed" for o in outcomes) else 0


def _build_nets(args: argparse.Namespace) -> int:
    from gps_sumo.scenario.build import build_all

    results = build_all(args.dir)
    for name, path, built, warnings in results:
        print(f"{name}: {'built' if built else 'cached'}, validated: {path}")
        for line in warnings:
            print(f"gps-sumo: {line}", file=sys.stderr)
    print(f"{len(results)} scenario(s) valid", file=sys.stderr)
    return 0


def _generate(args: argparse.Namespace) -> int:
    from gps_sumo.scenario.generate import DEFAULT_KINDS, generate

    folders = generate(args.out, args.count, args.seed, tuple(args.kinds or DEFAULT_KINDS),
                       args.obstacle_fraction)
    print(args.out)
    print(f"{len(folders)} scenario folder(s) and {args.out / 'tasks.yaml'}, built and "
          f"validated; train on all: gps-sumo train --scenario {args.out}", file=sys.stderr)
    return 0


def _cut_scenario(args: argparse.Namespace) -> int:
    from gps_sumo.scenario.cut import cut_scenario

    path = cut_scenario(args.source, args.out, args.margin)
    print(path)
    print(f"check it with: gps-sumo build-nets {args.out}", file=sys.stderr)
    return 0


def _new_scenario(args: argparse.Namespace) -> int:
    from gps_sumo.scenario.examples import EXAMPLES, write_example
    from gps_sumo.scenario.template import new_scenario

    path = (write_example(args.folder, args.base) if args.base in EXAMPLES
            else new_scenario(args.folder, args.base))
    print(path)
    print(f"edit it and the XML beside it, then: gps-sumo build-nets {args.folder}",
          file=sys.stderr)
    return 0


def _replay(args: argparse.Namespace) -> int:
    from gps_sumo.experiment import replay
    from gps_sumo.experiment.config import parse_set

    other_road = args.scenario is not None or args.obstacle or args.sets
    if other_road and (args.record or args.episode is not None or args.screenshot is not None):
        raise GpsSumoError("--scenario: replays one episode live or with --fcd; --record, "
                           "--episode and --screenshot are the run's own evaluation episodes")
    if args.record:
        for recording in replay.record_run(args.run, args.policy):
            print(recording.config)
        return 0
    if args.episode is None and args.screenshot is None:
        print(replay.replay_run(args.run, args.condition, args.seed, args.fcd, args.policy,
                                args.scenario, args.obstacle, parse_set(args.sets)))
        return 0
    recording = replay.recording_of(args.run, args.episode or 0)
    if args.screenshot is None:
        return replay.open_in_gui(recording)
    if not os.environ.get("DISPLAY"):
        return replay.rerun_under_xvfb(["replay", str(args.run), "--episode",
                                        str(args.episode or 0), "--screenshot",
                                        str(args.screenshot), *(["--at", str(args.at)]
                                                                if args.at is not None else [])])
    print(replay.screenshot_recording(recording, args.screenshot, args.at))
    return 0


def _migrate(args: argparse.Namespace) -> int:
    from gps_sumo.experiment.migrate import migrate_run

    for path in migrate_run(args.run, args.trust_pickles):
        print(path)
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    try:
        from gps_sumo.threads import limit_threads

        limit_threads(args.threads)
        if args.command == "train":
            return _train(args, argv)
        handlers = {"eval": _eval, "plot": _plot, "oracle": _oracle,
                    "build-nets": _build_nets, "new-scenario": _new_scenario,
                    "cut-scenario": _cut_scenario, "generate": _generate,
                    "sweep": _sweep, "replay": _replay, "migrate": _migrate}
        return handlers[args.command](args)
    except GpsSumoError as exc:
        print(f"gps-sumo: error: {exc}", file=sys.stderr)
        return USER_ERROR_EXIT_CODE
    except BrokenPipeError:  # stdout closed while printing (``| head -1``): stop quietly
        return _stdout_gone()
    except OSError as exc:  # a full disk, a file too large, a read-only file system anywhere
        from gps_sumo.safe_write import DISK_ERRNOS

        if exc.errno not in DISK_ERRNOS:
            raise
        where = exc.filename if exc.filename is not None else "a file"
        print(f"gps-sumo: error: {where}: cannot write ({exc.strerror or exc})", file=sys.stderr)
        return USER_ERROR_EXIT_CODE
    except KeyboardInterrupt:
        print("gps-sumo: interrupted (resume a training run with --resume RUN)", file=sys.stderr)
        return 130


BROKEN_PIPE_EXIT_CODE = 128 + 13  # as a shell reports a command ended by SIGPIPE


def _stdout_gone() -> int:
    """stdout's reader went away (``gps-sumo ... | head -1``): nothing more can be printed;
    point stdout at /dev/null so the interpreter's final flush does not raise again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):  # stdout is not a file (a test's capture)
        pass
    return BROKEN_PIPE_EXIT_CODE


def console_main() -> None:
    """``gps-sumo`` console script: :func:`main`, then stdout flushed (a closed pipe is exit
    code 141 without a traceback, as for any command a shell pipes into ``head``), and the
    command's worker processes reaped, so none is left behind when it exits."""
    from gps_sumo.worker_process import reap_children

    try:
        code = main()
        sys.stdout.flush()
    except BrokenPipeError:
        code = _stdout_gone()
    finally:
        remote = sys.modules.get("gps_sumo.nn.remote")  # a head start no run adopted (an error)
        if remote is not None:
            remote.stop_standby()
        reap_children()
    # what is left is the interpreter's exit: without its garbage-collection passes over every
    # object of scipy, scikit-learn and SUMO's bindings it takes 0.05 s instead of 0.25 s
    # (modules and atexit handlers are still torn down as usual)
    gc.freeze()
    sys.exit(code)


if __name__ == "__main__":
    console_main()
