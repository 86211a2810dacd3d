"""Resume never loses recorded rows, one process per run folder, a run stopped before its first
checkpoint restarts, the evaluation worker dies with its trainer, progress is shown without a
terminal and the final step count is printed (issue 11)."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gps_sumo.cli import main
from gps_sumo.experiment.loop import CHECKPOINT_FILE
from gps_sumo.experiment.run_folder import RunLock, load_run_file, save_run_file

FAST = ["--algo", "gps", "--scenario", "straight", "--set", "gps.global_policy=false",
        "--set", "env.sim.horizon=20", "--set", "eval.episodes=1"]


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 2-round GPS run (160 env steps; 4 samples x 20 steps per round)."""
    out = tmp_path_factory.mktemp("runs")
    assert main(["train", *FAST, "--steps", "160", "--out", str(out)]) == 0
    (run,) = out.glob("*/*/*")
    return run


def _copy(run: Path, tmp_path: Path) -> Path:
    dst = tmp_path / "run"
    shutil.copytree(run, dst)
    return dst


def _extend(run: Path, capsys: pytest.CaptureFixture[str]) -> str:
    assert main(["train", "--resume", str(run), "--steps", "240"]) == 0
    return capsys.readouterr().err


@pytest.mark.sumo
@pytest.mark.parametrize("damage", ["empty", "deleted", "header only", "garbage"])
def test_resume_rebuilds_lost_rows_from_the_checkpoint(
        finished_run: Path, tmp_path: Path, damage: str,
        capsys: pytest.CaptureFixture[str]) -> None:
    reference = _copy(finished_run, tmp_path / "ref")
    _extend(reference, capsys)
    run = _copy(finished_run, tmp_path)
    metrics = run / "metrics.csv"
    header = metrics.read_text().splitlines()[0]
    {"empty": lambda: metrics.write_text(""), "deleted": metrics.unlink,
     "header only": lambda: metrics.write_text(header + "\n"),
     "garbage": lambda: metrics.write_text("a,b\n1,2\n")}[damage]()
    err = _extend(run, capsys)
    assert "rebuilt its 3 rows from checkpoint.npz" in err
    ref_rows = reference.joinpath("metrics.csv").read_text().splitlines()
    rows = metrics.read_text().splitlines()
    assert len(rows) == len(ref_rows) == 5  # header, row 0, 3 rounds
    # the recorded rows come back byte for byte; the new round has the same env_steps
    assert rows[:4] == ref_rows[:4] and rows[4].split(",")[0] == ref_rows[4].split(",")[0]


@pytest.mark.sumo
def test_resume_with_an_old_checkpoint_and_no_rows_refuses(
        finished_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = _copy(finished_run, tmp_path)
    state = load_run_file(run, CHECKPOINT_FILE)
    del state["rows"]  # as written before the checkpoint held the rows
    save_run_file(run, CHECKPOINT_FILE, state)
    (run / "metrics.csv").write_text("")
    assert main(["train", "--resume", str(run), "--steps", "240"]) == 2
    err = capsys.readouterr().err.strip()
    assert "missing, empty or unreadable" in err and "does not hold the rows" in err
    assert (run / "metrics.csv").read_text() == ""


@pytest.mark.sumo
def test_a_second_process_on_the_same_run_folder_is_refused(
        finished_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = _copy(finished_run, tmp_path)
    before = {p.name: p.read_bytes() for p in run.iterdir() if p.is_file()}
    lock = RunLock(run)  # this process trains in it
    try:
        assert main(["train", "--resume", str(run), "--steps", "240"]) == 2
    finally:
        lock.release()
    err = capsys.readouterr().err.strip()
    assert f"run in use by PID {os.getpid()}" in err and "\n" not in err
    after = {p.name: p.read_bytes() for p in run.iterdir() if p.is_file()}
    assert after == before  # nothing rewritten, no duplicate rows
    assert main(["train", "--resume", str(run), "--steps", "240"]) == 0  # free again


@pytest.mark.sumo
def test_a_run_stopped_before_its_first_round_restarts_from_step_0(
        finished_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = _copy(finished_run, tmp_path)
    lines = (run / "metrics.csv").read_text().splitlines()
    (run / "metrics.csv").write_text("\n".join(lines[:2]) + "\n")  # row 0 only
    (run / CHECKPOINT_FILE).unlink()
    assert main(["train", "--resume", str(run)]) == 0
    err = capsys.readouterr().err
    assert "restarting the run from step 0" in err
    # the same seed redoes the same run
    assert (run / "metrics.csv").read_text().splitlines()[0] == lines[0]
    again = [r.split(",")[:3] for r in (run / "metrics.csv").read_text().splitlines()]
    assert again == [r.split(",")[:3] for r in lines]


@pytest.mark.sumo
def test_progress_lines_without_a_terminal_and_the_final_count(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["train", *FAST, "--steps", "100", "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err  # captured: not a terminal
    assert "gps straight: 0/100 env steps" in err
    assert "gps straight: 80/100 env steps, round 1, cost" in err
    # GPS samples whole batches: 2 rounds of 80 steps, the last started at 80
    assert ("gps straight: done: 160 env steps in 2 rounds, stopped at the budget 100 (a round "
            "is never cut short, the last one started at 80)") in err


def test_progress_bar_on_a_terminal() -> None:
    import io

    from gps_sumo.experiment.progress import Progress

    stream = io.StringIO()
    progress = Progress(100, 0, "gps straight", stream=stream, tty=True)
    progress.steps(40)
    progress.round_done(80, 1, 3.0)
    progress.close("done")
    text = stream.getvalue()
    assert "80/100" in text and "cost=3.0" in text and text.rstrip().endswith("done")


WORKER_SCRIPT = """
import time
from gps_sumo.experiment.config import resolve_config
from gps_sumo.experiment.evaluator import PolicyEvaluator

class Busy:  # a learner whose evaluation takes 10 minutes: the worker is busy, not waiting
    @staticmethod
    def act_for_payload(payload, env):
        time.sleep(600)

if __name__ == "__main__":
    ev = PolicyEvaluator(resolve_config(None, {"algo": "sac"}), Busy)
    ev._conn.send(("eval", {}))
    time.sleep(1)
    print(ev._proc.pid, flush=True)
    time.sleep(600)
"""


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie (dead, not reaped yet) counts as gone
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux")
def test_the_evaluation_worker_dies_with_a_sigkilled_trainer(tmp_path: Path) -> None:
    script = tmp_path / "trainer.py"
    script.write_text(WORKER_SCRIPT)
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": str(Path(__file__).parents[1])})
    try:
        worker = int(proc.stdout.readline())
        assert _alive(worker)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
        deadline = time.monotonic() + 10
        while _alive(worker) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not _alive(worker)
    finally:
        if proc.poll() is None:
            proc.kill()


@pytest.mark.sumo
def test_a_run_keeps_a_copy_of_its_scenario_and_warns_when_the_source_changed(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from gps_sumo.scenario.loader import nets_root

    folder = tmp_path / "mine"
    shutil.copytree(nets_root() / "straight", folder, ignore=shutil.ignore_patterns(".build"))
    out = tmp_path / "runs"
    args = [a if a != "straight" else str(folder) for a in FAST]
    assert main(["train", *args, "--steps", "80", "--out", str(out)]) == 0
    run = Path(capsys.readouterr().out.strip().splitlines()[-1])
    copy = run / "scenario" / "mine"
    assert sorted(p.name for p in copy.iterdir()) == sorted(
        p.name for p in folder.iterdir() if p.name != ".build")
    assert main(["eval", str(run), "--episodes", "1"]) == 0
    before = capsys.readouterr()
    assert "warning" not in before.err
    yaml_file = folder / "scenario.yaml"
    yaml_file.write_text(yaml_file.read_text().replace("v_ref: 8.0", "v_ref: 3.0"))
    assert main(["eval", str(run), "--episodes", "1"]) == 0
    after = capsys.readouterr()
    assert f"{yaml_file} changed or is gone since this run started" in after.err
    assert json.loads(after.out)["cost_mean"] == json.loads(before.out)["cost_mean"]


@pytest.mark.sumo
def test_a_run_from_before_a_new_metrics_column_resumes(
        finished_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A run recorded before GPS wrote ``dyn_reg`` (its metrics.csv and checkpoint rows without
    it) extends as one recorded with it: the same rows, nan in the column where it was not yet
    written, and the same new round."""
    reference = _copy(finished_run, tmp_path / "ref")
    _extend(reference, capsys)
    run = _copy(finished_run, tmp_path)
    metrics = run / "metrics.csv"
    lines = [ln.split(",") for ln in metrics.read_text().splitlines()]
    at = lines[0].index("dyn_reg")
    metrics.write_text("".join(",".join(ln[:at] + ln[at + 1:]) + "\n" for ln in lines))
    state = load_run_file(run, CHECKPOINT_FILE)
    for row in state["rows"]:
        del row["dyn_reg"]
    save_run_file(run, CHECKPOINT_FILE, state)
    _extend(run, capsys)
    ref_rows = [ln.split(",") for ln in reference.joinpath("metrics.csv").read_text().splitlines()]
    rows = [ln.split(",") for ln in metrics.read_text().splitlines()]
    assert rows[0] == ref_rows[0] and len(rows) == len(ref_rows) == 5
    for old, ref in zip(rows[1:4], ref_rows[1:4], strict=True):
        assert old[at] == "nan" and old[:at] + old[at + 1:] == ref[:at] + ref[at + 1:]
    timing = {rows[0].index(c) for c in ("wall_s", "sample_s", "fit_s", "opt_s", "global_s",
                                         "eval_s") if c in rows[0]}
    assert [v for i, v in enumerate(rows[4]) if i not in timing] == [
        v for i, v in enumerate(ref_rows[4]) if i not in timing]
