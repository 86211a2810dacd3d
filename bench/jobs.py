"""Training jobs of the benchmark scripts and how their outcomes are stored. The jobs themselves
run on the sweep runner of ``gps-sumo sweep`` (:mod:`gps_sumo.experiment.sweep`, local pool or
Ray; ``common.run_pool``).

A finished job's small files (``metrics.csv``, ``config.yaml``, ``command.txt``, optionally
``eval.json``, and ``bench_run.json`` with the command, wall time and the source run folder) are
copied into its *result folder* (:func:`store_outcome`); checkpoints and policies stay in the
git-ignored run folder. A result folder holding ``metrics.csv`` and ``config.yaml`` counts as
done (:func:`is_done`). Result folders are written to a temporary sibling and renamed, so an
interrupted copy never counts as done.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import threading
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parent.parent
EVAL_FILE = "eval.json"
RUN_INFO_FILE = "bench_run.json"

_print_lock = threading.Lock()


def log(message: str) -> None:
    """Thread-safe progress line on stderr."""
    with _print_lock:
        print(message, file=sys.stderr, flush=True)


def write_result(path: Path, result: Any) -> Path:
    """A benchmark's figures as JSON at ``path`` (its folder made, written atomically); prints
    where they went."""
    from gps_sumo.experiment.run_folder import atomic_write_bytes

    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(path, (json.dumps(result, indent=2) + "\n").encode("utf-8"))
    print(f"wrote {path}")
    return path


def replace_marked_block(path: Path, begin: str, end: str, text: str) -> None:
    """Rewrite what lies between the lines ``begin`` and ``end`` of the markdown file ``path``
    with ``text`` (a generated table in a hand-written page); exits if ``begin`` is missing."""
    head, _, rest = path.read_text().partition(begin)
    _, _, tail = rest.partition(end)
    if not rest:
        raise SystemExit(f"{path}: no '{begin}' marker")
    path.write_text(f"{head}{begin}\n{text}\n{end}{tail}")


def cli_command() -> list[str]:
    """The ``gps-sumo`` command of THIS interpreter (its venv), as an argv prefix."""
    return [sys.executable, "-m", "gps_sumo.cli"]


def run_cli(args: list[str], env: Mapping[str, str] | None = None) -> str:
    """Run ``gps-sumo ARGS`` in a subprocess from the repository (``env``: variables added to
    this process's); its stdout, or SystemExit with the command and its stderr's tail."""
    import shlex
    import subprocess

    proc = subprocess.run([*cli_command(), *args], cwd=REPO, capture_output=True, text=True,
                          env={**os.environ, **(env or {})}, check=False)
    if proc.returncode != 0:
        raise SystemExit(f"gps-sumo {shlex.join(args)}: exit {proc.returncode}: "
                         f"{proc.stderr[-2000:]}")
    return proc.stdout


SMALL_FILES = ("metrics.csv", "config.yaml", "command.txt")  # a run's files a result keeps


def train_and_evaluate(train_args: list[str], runs: Path, eval_args: list[str], dest: Path
                       ) -> None:
    """``gps-sumo train TRAIN_ARGS --out RUNS``, then ``gps-sumo eval RUN EVAL_ARGS``; the
    run's small files and ``eval.json`` go to ``dest``."""
    out = run_cli(["train", *train_args, "--out", str(runs)])
    run_dir = Path(out.strip().splitlines()[-1])
    log(f"evaluating {run_dir}")
    evaluation = json.loads(run_cli(["eval", str(run_dir), *eval_args]))
    dest.mkdir(parents=True, exist_ok=True)
    for name in SMALL_FILES:
        if (run_dir / name).is_file():
            shutil.copy2(run_dir / name, dest / name)
    write_result(dest / "eval.json", evaluation)


@dataclass(frozen=True)
class Job:
    """One training run: ``gps-sumo train`` with these keys (``sets``: ``KEY=VALUE`` config
    overrides), its small files kept in ``dest``."""

    algo: str
    scenario: str
    obstacle: bool
    seed: int
    steps: int
    dest: Path  # result folder (docs/results/...)
    sets: tuple[str, ...] = ()

    @property
    def label(self) -> str:
        """``<scenario>[-obstacle]/<algo>/seed<N>``."""
        scen = f"{self.scenario}-obstacle" if self.obstacle else self.scenario
        return f"{scen}/{self.algo}/seed{self.seed}"

    def entry(self) -> dict[str, Any]:
        """The job as a sweep run entry (:func:`gps_sumo.experiment.sweep.plan_entries`)."""
        from gps_sumo.experiment.config import parse_set

        return {"algo": self.algo, "scenario": self.scenario, "obstacle": self.obstacle,
                "seed": self.seed, "steps": self.steps, **parse_set(list(self.sets))}


def is_done(dest: Path) -> bool:
    """A result folder counts as done when it holds metrics.csv and config.yaml."""
    return all((dest / name).is_file() for name in ("metrics.csv", "config.yaml"))


def _atomic_dir(dest: Path, fill: Callable[[Path], None]) -> None:
    """Write a folder via a temporary sibling, then rename it into place."""
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.with_name(f".{dest.name}.tmp-{os.getpid()}-{threading.get_ident()}")
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir()
    try:
        fill(tmp)
        if dest.exists():
            shutil.rmtree(dest)
        tmp.rename(dest)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)


def store_outcome(job: Job, run_dir: Path, files: Mapping[str, bytes],
                  evaluation: Mapping[str, Any] | None, info: Mapping[str, Any]) -> None:
    """Write a finished run's small ``files`` (+ ``evaluation`` as eval.json, ``info`` as
    bench_run.json with the job's command, budget and source run folder) atomically to
    ``job.dest``."""
    command = files.get("command.txt", b"").decode(errors="replace").strip()
    record = {"command": command, "source_run": str(run_dir), "steps_budget": job.steps,
              "sets": list(job.sets), **info}

    def fill(tmp: Path) -> None:
        for name, data in files.items():
            (tmp / name).write_bytes(data)
        if evaluation is not None:
            (tmp / EVAL_FILE).write_text(json.dumps(evaluation, indent=2) + "\n")
        (tmp / RUN_INFO_FILE).write_text(json.dumps(record, indent=2) + "\n")

    _atomic_dir(job.dest, fill)


def add_evaluation(dest: Path, evaluation: Mapping[str, Any] | None, message: str,
                   episodes: int) -> None:
    """A stored result's late evaluation: ``eval.json`` (when there is one) and the ``eval``
    fields of its ``bench_run.json``, each written atomically; the rest is kept."""
    from gps_sumo.experiment.run_folder import atomic_write_bytes

    if evaluation is not None:
        atomic_write_bytes(dest / EVAL_FILE, (json.dumps(evaluation, indent=2) + "\n").encode())
    info_file = dest / RUN_INFO_FILE
    try:
        info = json.loads(info_file.read_text())
    except (OSError, json.JSONDecodeError):
        info = {}
    info.update(eval=message, eval_episodes=episodes)
    atomic_write_bytes(info_file, (json.dumps(info, indent=2) + "\n").encode())
