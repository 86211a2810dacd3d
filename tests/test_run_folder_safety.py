"""Run folders are data, not code (#28, the run-folder half): nothing read back from a run folder
is unpickled (hostile pickles never run under eval, eval --policy global, replay, train --resume
or a sweep re-run), run files are never written through a symlink, a full disk is one line and
leaves a resumable run, eval labels a policy by the learner that wrote it, an edited scenario
copy is caught by its hash, a torn metrics row is reported, and a resume whose checkpoint does
not match its run is refused before anything is rewritten."""

from __future__ import annotations

import errno
import io
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from run_folder_fixtures import (
    GPS_RUN,
    Touch,
    copy_run,
    hostile,
    one_line_error,
    run_files,
    train_runs,
)

from gps_sumo.cli import main
from gps_sumo.errors import GpsSumoError
from gps_sumo.experiment.metrics import MetricsWriter, read_metrics
from gps_sumo.experiment.run_folder import (
    CHECKPOINT_FILE,
    GLOBAL_POLICY_FILE,
    LEGACY_FILES,
    POLICY_FILE,
    load_run_file,
    save_run_file,
)
from gps_sumo.experiment.snapshot import SNAPSHOT_DIR, SOURCES_FILE, snapshot_paths
from gps_sumo.safe_write import atomic_write_bytes
from gps_sumo.state_tree import StateFileError, load_state


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A one-round GPS run (with its network) and a one-round CEM run."""
    return train_runs(tmp_path_factory)


# ----------------------------------------------------------------------- hostile pickles
@pytest.mark.sumo
@pytest.mark.parametrize("command", ["eval", "replay"])
def test_a_hostile_policy_file_is_never_unpickled(runs: dict[str, Path], tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str],
                                                  command: str) -> None:
    marker = tmp_path / "ran"
    run = copy_run(runs["gps"], tmp_path)
    (run / POLICY_FILE).write_bytes(hostile(marker))
    extra = ["--fcd", str(tmp_path / "trace.xml")] if command == "replay" else ["--episodes", "1"]
    one_line_error(capsys, [command, str(run), *extra], str(run / POLICY_FILE), "migrate")
    (run / POLICY_FILE).unlink()  # a run folder of the old format: policy.pkl only
    (run / LEGACY_FILES[POLICY_FILE]).write_bytes(hostile(marker))
    one_line_error(capsys, [command, str(run), *extra], "--trust-pickles")
    assert not marker.exists()


@pytest.mark.sumo
def test_eval_of_the_global_policy_reads_no_policy_file(runs: dict[str, Path], tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]
                                                        ) -> None:
    import torch

    marker = tmp_path / "ran"
    run = copy_run(runs["gps"], tmp_path)
    (run / POLICY_FILE).write_bytes(hostile(marker))
    assert main(["eval", str(run), "--policy", "global", "--episodes", "1"]) == 0
    out = yaml.safe_load(capsys.readouterr().out)  # JSON is YAML
    assert out["policy"] == "global" and out["algo"] == "gps" and out["env_steps"] == 80
    buffer = io.BytesIO()
    torch.save({"format": "x", "payload": Touch(marker)}, buffer)  # a crafted network file
    (run / GLOBAL_POLICY_FILE).write_bytes(buffer.getvalue())
    one_line_error(capsys, ["eval", str(run), "--policy", "global"], "not plain weights")
    assert not marker.exists()


@pytest.mark.sumo
def test_train_resume_never_unpickles_the_checkpoint(runs: dict[str, Path], tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    marker = tmp_path / "ran"
    run = copy_run(runs["gps"], tmp_path)
    (run / CHECKPOINT_FILE).write_bytes(hostile(marker))
    before = run_files(run)
    one_line_error(capsys, ["train", "--resume", str(run), "--steps", "160"],
                    str(run / CHECKPOINT_FILE))
    (run / CHECKPOINT_FILE).unlink()
    (run / LEGACY_FILES[CHECKPOINT_FILE]).write_bytes(hostile(marker))
    one_line_error(capsys, ["train", "--resume", str(run), "--steps", "160"],
                    f"gps-sumo migrate {run} --trust-pickles")
    assert not marker.exists()
    assert {k: v for k, v in run_files(run).items() if "checkpoint" not in k} == {
        k: v for k, v in before.items() if "checkpoint" not in k}  # nothing rewritten


@pytest.mark.sumo
def test_a_sweep_rerun_never_unpickles_and_keeps_an_old_run(tmp_path: Path) -> None:
    from gps_sumo.experiment.sweep import plan, run_job

    sweep = tmp_path / "s.yaml"
    common = ("set: {eval.episodes: 1, env.sim.horizon: 20, gps.global_policy: false}\n"
              "runs: [{algo: gps, steps: %d}]\n")
    sweep.write_text(common % 80)
    (job,) = plan(sweep, tmp_path / "out")[0]
    assert run_job(job).status == "done"
    marker = tmp_path / "ran"
    (job.run_dir / CHECKPOINT_FILE).write_bytes(hostile(marker))
    sweep.write_text(common % 160)  # a larger budget extends the stored run
    (job,) = plan(sweep, tmp_path / "out")[0]
    outcome = run_job(job)
    assert outcome.status == "failed" and str(job.run_dir / CHECKPOINT_FILE) in outcome.error
    (job.run_dir / CHECKPOINT_FILE).unlink()  # an old-format run: resumed, never deleted
    (job.run_dir / LEGACY_FILES[CHECKPOINT_FILE]).write_bytes(hostile(marker))
    outcome = run_job(job)
    assert outcome.status == "failed" and "--trust-pickles" in outcome.error
    assert (job.run_dir / "metrics.csv").is_file() and not marker.exists()


def test_pickled_arrays_inside_a_state_file_are_refused(tmp_path: Path) -> None:
    marker = tmp_path / "ran"
    save_run_file(tmp_path, POLICY_FILE, {"kind": "linear_gaussian", "x": np.zeros(3)})
    with np.load(tmp_path / POLICY_FILE) as npz:
        arrays = {name: npz[name] for name in npz.files}
    arrays["a0"] = np.array([Touch(marker)], dtype=object)  # needs allow_pickle to load
    np.savez(tmp_path / "hostile.npz", **arrays)
    with pytest.raises(StateFileError, match=r"hostile\.npz: unreadable state file"):
        load_state(tmp_path / "hostile.npz", "policy")
    assert not marker.exists()


# ----------------------------------------------------------------------- links, full disks
def test_writes_never_follow_a_symlink(tmp_path: Path) -> None:
    outside = tmp_path / "outside.csv"
    outside.write_text("env_steps,cost_mean,cost_std,wall_s\n0,1.5,0.0,0.0\n")  # valid: appendable
    precious = outside.read_text()
    run = tmp_path / "run"
    run.mkdir()
    (run / "metrics.csv").symlink_to(outside)
    with pytest.raises(GpsSumoError, match="symbolic link") as info:
        MetricsWriter(run / "metrics.csv", ["env_steps", "cost_mean", "cost_std", "wall_s"])
    assert "\n" not in str(info.value)
    atomic_write_bytes(run / "metrics.csv", b"new\n")  # replaces the link itself
    assert outside.read_text() == precious and not (run / "metrics.csv").is_symlink()


def test_the_lock_and_the_event_folder_are_never_written_through_a_link(tmp_path: Path) -> None:
    from gps_sumo.experiment.run_folder import RunLock
    from gps_sumo.experiment.tensorboard import tensorboard_dir

    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "notes.txt").write_text("precious")
    run = tmp_path / "run"
    run.mkdir()
    (run / ".lock").symlink_to(outside / "notes.txt")
    with pytest.raises(GpsSumoError, match="symbolic link") as info:
        RunLock(run)
    assert "\n" not in str(info.value) and (outside / "notes.txt").read_text() == "precious"
    (run / "tensorboard").symlink_to(outside)
    with pytest.raises(GpsSumoError, match="leads out of the run folder"):
        tensorboard_dir(run, None)
    assert tensorboard_dir(run, tmp_path / "tb") == tmp_path / "tb" / Path(*run.parts[-3:])


@pytest.mark.sumo
def test_replay_record_never_writes_through_a_link(runs: dict[str, Path], tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    run = copy_run(runs["gps"], tmp_path)
    outside = tmp_path / "outside"
    (outside / "episode0").mkdir(parents=True)
    (outside / "episode0" / "notes.txt").write_text("precious")
    (run / "replay").symlink_to(outside)
    one_line_error(capsys, ["replay", str(run), "--record"], "leads out of the run folder")
    assert (outside / "episode0" / "notes.txt").read_text() == "precious"


@pytest.mark.sumo
def test_resume_through_a_symlinked_metrics_file_writes_nothing_outside(
        runs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = copy_run(runs["gps"], tmp_path)
    outside = tmp_path / "outside.csv"
    outside.write_bytes((run / "metrics.csv").read_bytes())
    before = outside.read_bytes()
    (run / "metrics.csv").unlink()
    (run / "metrics.csv").symlink_to(outside)
    code = main(["train", "--resume", str(run), "--steps", "160"])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert outside.read_bytes() == before
    if code == 0:  # the link was replaced by the run's own file
        assert not (run / "metrics.csv").is_symlink()
        assert read_metrics(run / "metrics.csv")["env_steps"].tolist() == [0, 80, 160]
    else:
        assert code == 2 and "symbolic link" in err


@pytest.mark.parametrize("code", [errno.ENOSPC, errno.EFBIG, errno.EROFS])
def test_disk_errors_are_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                  code: int) -> None:
    import gps_sumo.safe_write

    def full(fd: int) -> None:
        raise OSError(code, "simulated")

    monkeypatch.setattr(gps_sumo.safe_write.os, "fsync", full)
    with pytest.raises(GpsSumoError, match=r"x\.npz: cannot write \(simulated\)") as info:
        atomic_write_bytes(tmp_path / "x.npz", b"data")
    assert "\n" not in str(info.value) and list(tmp_path.iterdir()) == []  # no temp file left
    monkeypatch.undo()
    writer = MetricsWriter(tmp_path / "m.csv", ["env_steps", "cost_mean", "cost_std", "wall_s"])

    class Full(io.StringIO):
        def flush(self) -> None:
            raise OSError(code, "simulated")

    writer._file = Full()  # type: ignore[assignment]
    with pytest.raises(GpsSumoError, match=r"m\.csv: cannot write \(simulated\)"):
        writer.write({"env_steps": 0, "cost_mean": 1.0, "cost_std": 0.0, "wall_s": 0.0})
    writer.close()


@pytest.mark.parametrize("code", [errno.ENOSPC, errno.EFBIG, errno.EROFS])
def test_a_disk_error_in_any_command_is_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str],
                                                 code: int) -> None:
    import gps_sumo.experiment.plot

    target = tmp_path / "curves.png"

    def full(*args: Any, **kwargs: Any) -> None:
        raise OSError(code, "simulated", str(target))

    monkeypatch.setattr(gps_sumo.experiment.plot, "discover_runs", lambda paths, *rest: [])
    monkeypatch.setattr(gps_sumo.experiment.plot, "plot_learning_curves", full)
    one_line_error(capsys, ["plot", str(tmp_path), "-o", str(target)],
                    f"{target}: cannot write (simulated)")


@pytest.mark.sumo
def test_a_full_disk_at_the_first_checkpoint_leaves_a_resumable_run(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    import gps_sumo.experiment.run_folder
    import gps_sumo.state_tree

    kinds: list[str] = []  # the kind of state file being written
    savez, save_state = np.savez, gps_sumo.state_tree.save_state

    def noting_the_kind(path: Path, tree: Any, kind: str) -> None:
        kinds.append(kind)
        save_state(path, tree, kind)

    def checkpoint_fails(f: Any, *args: Any, **kwargs: Any) -> None:
        if kinds[-1] == "checkpoint":  # the policy files of rows 0 and 1 go through
            raise OSError(errno.ENOSPC, "No space left on device")
        savez(f, *args, **kwargs)

    monkeypatch.setattr(gps_sumo.state_tree.np, "savez", checkpoint_fails)
    monkeypatch.setattr(gps_sumo.experiment.run_folder, "save_state", noting_the_kind)
    argv = [*GPS_RUN[:-1], "160", "--out", str(tmp_path)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    (line,) = [ln for ln in err.splitlines() if not ln.startswith("gps straight: ")]  # progress
    assert line.startswith("gps-sumo: error: ") and "Traceback" not in err
    assert f"{CHECKPOINT_FILE}: cannot write (No space left" in line
    monkeypatch.undo()
    (run,) = tmp_path.glob("*/*/*")
    assert str(run) in line and not (run / CHECKPOINT_FILE).exists()
    assert read_metrics(run / "metrics.csv")["round"].tolist() == [0]  # no row without its
    assert main(["train", "--resume", str(run)]) == 0  # checkpoint: it restarts from step 0
    assert read_metrics(run / "metrics.csv")["env_steps"].tolist() == [0, 80, 160]


# ----------------------------------------------------------------------- silent results
@pytest.mark.sumo
def test_eval_labels_the_policy_by_the_learner_that_wrote_it(
        runs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = copy_run(runs["gps"], tmp_path)
    config = yaml.safe_load((run / "config.yaml").read_text())
    reference_code = main(["eval", str(run), "--episodes", "1"])
    reference = yaml.safe_load(capsys.readouterr().out)
    config["algo"] = "cem"
    (run / "config.yaml").write_text(yaml.safe_dump(config))
    assert reference_code == 0 and main(["eval", str(run), "--episodes", "1"]) == 0
    captured = capsys.readouterr()
    result = yaml.safe_load(captured.out)
    assert result["algo"] == reference["algo"] == "gps"
    assert result["cost_mean"] == reference["cost_mean"]
    assert f"{run / 'config.yaml'} says algo 'cem'" in captured.err
    assert f"{run / POLICY_FILE} was written by 'gps'" in captured.err


def _own_source(run: Path, tmp_path: Path) -> Path:
    """Point the run's scenario copy at a source folder of its own (the same bytes)."""
    root = run / SNAPSHOT_DIR
    entries = yaml.safe_load((root / SOURCES_FILE).read_text())
    source = tmp_path / "source"
    shutil.copytree(Path(entries[0]["source"]), source)
    entries[0]["source"] = str(source)
    (root / SOURCES_FILE).write_text(yaml.safe_dump(entries))
    return source


@pytest.mark.sumo
def test_an_edited_scenario_copy_is_caught_by_its_hash(runs: dict[str, Path], tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]
                                                       ) -> None:
    run = copy_run(runs["gps"], tmp_path)
    source = _own_source(run, tmp_path)
    entries = yaml.safe_load((run / SNAPSHOT_DIR / SOURCES_FILE).read_text())
    copy = run / SNAPSHOT_DIR / entries[0]["copy"] / "scenario.yaml"
    assert set(entries[0]["sha256"]) == set(entries[0]["files"])
    assert snapshot_paths(run) == () and capsys.readouterr().err == ""
    copy.write_text(copy.read_text() + "# edited\n")
    assert snapshot_paths(run) == ()  # the unchanged source, and the copy is named
    err = capsys.readouterr().err
    assert f"{copy} was edited" in err and f"unchanged source {source / 'scenario.yaml'}" in err
    (source / "scenario.yaml").write_text(copy.read_text())
    with pytest.raises(GpsSumoError, match="no copy of the run's scenario is left") as info:
        snapshot_paths(run)
    assert str(info.value).startswith(str(copy))
    shutil.copy2(runs["gps"] / SNAPSHOT_DIR / entries[0]["copy"] / "scenario.yaml", copy)
    assert snapshot_paths(run) == (str(run / SNAPSHOT_DIR / entries[0]["copy"]),)
    assert f"{source / 'scenario.yaml'} changed or is gone" in capsys.readouterr().err


def test_a_torn_last_row_gives_a_warning(tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "metrics.csv"
    path.write_text("env_steps,cost_mean,cost_std,wall_s\n0,1.5,0.1,0.0\n80,1.2,0.")
    m = read_metrics(path)
    assert m["env_steps"].tolist() == [0.0] and m["cost_mean"].tolist() == [1.5]
    err = capsys.readouterr().err
    assert f"warning: {path} line 3: an incomplete last row" in err
    path.write_text("env_steps,cost_mean,cost_std,wall_s\n0,1.5,0.1,0.0\n80,1.2,0.0,2")
    assert read_metrics(path)["env_steps"].tolist() == [0.0, 80.0]  # complete: kept, silent
    assert capsys.readouterr().err == ""


# ----------------------------------------------------------------------- resume mismatches
@pytest.mark.sumo
@pytest.mark.parametrize("damage", ["cem checkpoint", "edited algo", "edited scenario key",
                                    "edited env"])
def test_a_mismatched_resume_is_one_line_and_rewrites_nothing(
        runs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str],
        damage: str) -> None:
    run = copy_run(runs["gps"], tmp_path)
    config = yaml.safe_load((run / "config.yaml").read_text())
    if damage == "cem checkpoint":
        shutil.copy2(runs["cem"] / CHECKPOINT_FILE, run / CHECKPOINT_FILE)
        match = "a checkpoint of a 'cem' run, but config.yaml says algo 'gps'"
    elif damage == "edited algo":
        config["gps"]["kl_step"] = config["gps"]["kl_step"] * 2
        match = "config.yaml was edited since this checkpoint (gps.kl_step changed)"
    elif damage == "edited scenario key":
        config["env"] = {**config["env"], "sim.horizon": 30}
        match = "(env.sim.horizon changed)"
    else:  # the scenario's files changed under a run that keeps no copy of them
        state = load_run_file(run, CHECKPOINT_FILE)
        state["env"]["horizons"] = [h + 5 for h in state["env"]["horizons"]]
        save_run_file(run, CHECKPOINT_FILE, state)
        match = "its scenario was edited"
    (run / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=True))
    before = run_files(run)
    one_line_error(capsys, ["train", "--resume", str(run), "--steps", "160"],
                    str(run / CHECKPOINT_FILE), match, "cannot resume")
    assert run_files(run) == before



@pytest.mark.sumo
def test_a_setting_added_since_the_checkpoint_is_not_a_mismatch(
        runs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = copy_run(runs["gps"], tmp_path)
    state = load_run_file(run, CHECKPOINT_FILE)
    recorded = yaml.safe_load(state["config"])
    del recorded["gps"]["kl_step"]  # as a checkpoint of a version before the setting
    state["config"] = yaml.safe_dump(recorded)
    save_run_file(run, CHECKPOINT_FILE, state)
    assert main(["train", "--resume", str(run), "--steps", "160"]) == 0
    assert read_metrics(run / "metrics.csv")["env_steps"].tolist() == [0, 80, 160]
