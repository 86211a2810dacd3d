"""Hostile inputs (#28, the inputs half): scenario folders, configs, sweep files and run folders
are data from elsewhere. Every fixture here is made in the test: a netconvert log target, an
alias bomb, YAML nested past the limit, duplicate keys, non-UTF-8 files, a foreign folder in a
sweep path, plot targets that are a run's own files, filesystem errors and the edge cases of
the issue's list. Each case is one line (exit code 2 on the CLI) and leaves the files alone."""

from __future__ import annotations

import dataclasses
import errno
import re
import shutil
import subprocess
import sys
import time
import tracemalloc
import types
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml

import gps_sumo  # noqa: F401  (registers the ids)
from gps_sumo.cli import BROKEN_PIPE_EXIT_CODE, main
from gps_sumo.errors import ConfigError, EnvStateError, GpsSumoError, ScenarioError
from gps_sumo.experiment.metrics import REQUIRED_COLUMNS, MetricsWriter
from gps_sumo.experiment.run_folder import RunLock, create_run_folder, write_run_files
from gps_sumo.scenario.build import build_net, netconvert_binary
from gps_sumo.scenario.loader import load_scenario, nets_root
from gps_sumo.scenario.netconvert_options import (
    BOOL_OPTIONS,
    VALUE_OPTIONS,
    netconvert_args_problem,
)
from gps_sumo.yaml_io import MAX_DEPTH, MAX_FILE_BYTES, MAX_NODES, NumberLoader, load_yaml

REPO = Path(__file__).resolve().parents[1]


def _one_line_error(capsys: pytest.CaptureFixture[str], code: int, *needles: str) -> str:
    """The CLI's stderr, checked: exit code 2, one line, no traceback, every needle in it."""
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert err.startswith("gps-sumo: error:") and "\n" not in err and "Traceback" not in err, err
    for needle in needles:
        assert needle in err, err
    return err


def _scenario_copy(tmp_path: Path, base: str = "straight", name: str = "mine") -> Path:
    folder = tmp_path / name
    shutil.copytree(nets_root() / base, folder, ignore=shutil.ignore_patterns(".build"))
    return folder


def _edit_scenario(folder: Path, edit: dict[str, object]) -> None:
    """Set dotted keys of the folder's scenario.yaml (plain YAML written back)."""
    path = folder / "scenario.yaml"
    data = yaml.safe_load(path.read_text())
    for dotted, value in edit.items():
        *parents, leaf = dotted.split(".")
        node = data
        for part in parents:
            node = node[part]
        node[leaf] = value
    path.write_text(yaml.safe_dump(data, sort_keys=False))


# ------------------------------------------------------------- net.netconvert_args allow-list
def _netconvert_help() -> dict[str, str]:
    """``{long option name: its type ('' for a switch)}`` from the installed netconvert."""
    out = subprocess.run([netconvert_binary(), "--help"], capture_output=True, text=True,
                         timeout=60, check=False).stdout
    options = {}
    for line in out.splitlines():
        m = re.match(r"^\s+(?:-\w, )?--([\w.\-]+)(?: ([A-Z][A-Z\[\]]*))?(?:\s{2,}|$)", line)
        if m:
            options[m.group(1)] = m.group(2) or ""
    assert len(options) > 300, "netconvert --help no longer parses"
    return options


@pytest.mark.sumo
def test_the_allow_list_is_netconvert_s_own_options_none_of_them_a_file() -> None:
    options = _netconvert_help()
    for name in VALUE_OPTIONS:
        assert name in options, f"--{name}: not a netconvert option"
        assert options[name] not in ("", "FILE"), f"--{name}: type {options[name]!r}"
    for name in BOOL_OPTIONS:
        assert name in options and options[name] == "", f"--{name}: not a switch"
    assert not VALUE_OPTIONS & BOOL_OPTIONS
    files = {n for n, t in options.items() if t == "FILE"}
    assert {"log", "output-file", "plain-output-prefix", "configuration-file", "error-log",
            "message-log", "node-files"} <= files
    assert not files & (VALUE_OPTIONS | BOOL_OPTIONS)
    file_words = {"output", "file", "files", "prefix", "log", "dir", "input", "save",
                  "configuration", "schema", "template"}
    named_files = {n for n in options if file_words & set(re.split(r"[.\-]", n))}
    assert {"log", "log.timestamps", "plain-output-prefix", "output.street-names"} <= named_files
    assert not named_files & (VALUE_OPTIONS | BOOL_OPTIONS)


@pytest.mark.parametrize("args", [
    ["--log", "/tmp/x"], ["--log=/tmp/x"], ["-l", "/tmp/x"], ["--error-log", "/tmp/x"],
    ["--message-log", "/tmp/x"], ["--plain-output-prefix", "/tmp/p"], ["-p", "/tmp/p"],
    ["--output-file", "/tmp/n.xml"], ["-o", "/tmp/n.xml"], ["-c", "/tmp/c.cfg"],
    ["--configuration-file=/tmp/c.cfg"], ["--save-configuration", "/tmp/c.cfg"],
    ["--node-files", "/tmp/n.xml"], ["--junctions.corner-detail", "--log"],
    ["--no-turnarounds", "true", "--log=/tmp/x"], ["--no-turnarounds=/tmp/x"],
    ["/tmp/x"], ["--junctions.corner-detail"], ["--sumo-net-file", "/tmp/n.xml"],
])
def test_netconvert_options_that_name_a_file_are_refused(args: list[str]) -> None:
    problem = netconvert_args_problem(args)
    assert problem is not None and "\n" not in problem


@pytest.mark.parametrize("args", [
    [], ["--no-turnarounds", "true"], ["--no-turnarounds"], ["--junctions.corner-detail", "5"],
    ["--no-warnings"], ["--default.speed=13.9"], ["--offset.x", "-5"], ["--seed", "3"],
    ["--tls.set", "J1,J2"], ["--geometry.remove", "--junctions.join", "false"],
])
def test_netconvert_options_that_shape_the_network_are_accepted(args: list[str]) -> None:
    assert netconvert_args_problem(args) is None


def test_a_netconvert_log_target_outside_is_refused_and_left_untouched(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    prefix = tmp_path / "plain" / "net"
    for args in (["--log", str(victim)], ["--plain-output-prefix", str(prefix)],
                 [f"--error-log={victim}"]):
        folder = _scenario_copy(tmp_path, name="shared")
        _edit_scenario(folder, {"net.netconvert_args": args})
        _one_line_error(capsys, main(["build-nets", str(folder)]),
                        str(folder / "scenario.yaml"), "net.netconvert_args")
        with pytest.raises(ConfigError, match=r"net\.netconvert_args"):  # gym.make(...).reset()
            gym.make("gps_sumo/Scenario-v0", scenario=str(folder))
        assert not (folder / ".build").exists()
        shutil.rmtree(folder)
    assert victim.read_text() == "precious\n"
    assert not prefix.parent.exists()


def test_an_override_cannot_add_a_log_option(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    code = main(["train", "--set", f"env.net.netconvert_args=[--log, {victim}]",
                 "--out", str(tmp_path / "runs")])
    _one_line_error(capsys, code, "net.netconvert_args")
    assert victim.read_text() == "precious\n" and not (tmp_path / "runs").exists()


def test_a_spec_built_in_code_is_checked_when_it_is_built(tmp_path: Path) -> None:
    folder = _scenario_copy(tmp_path)
    spec = load_scenario(folder)
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    bad = dataclasses.replace(spec, net=dataclasses.replace(
        spec.net, netconvert_args=("--log", str(victim))))
    with pytest.raises(ScenarioError, match=r"net\.netconvert_args"):
        build_net(bad)
    assert victim.read_text() == "precious\n"


@pytest.mark.sumo
def test_allowed_netconvert_args_still_build(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    folder = _scenario_copy(tmp_path)
    _edit_scenario(folder, {"net.netconvert_args": ["--default.speed", "13.9",
                                                    "--no-warnings"]})
    assert main(["build-nets", str(folder)]) == 0, capsys.readouterr().err
    assert len(list((folder / ".build").glob("*/*.net.xml"))) == 1


@pytest.mark.parametrize("where", ["{outside}", "../outside.rou.xml", "link.rou.xml"])
def test_scenario_files_outside_the_folder_are_refused(
        where: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A shared scenario must not read (and a run must not copy) a file from elsewhere."""
    folder = _scenario_copy(tmp_path)
    outside = tmp_path / "outside.rou.xml"
    shutil.copy(folder / "straight.rou.xml", outside)
    (folder / "link.rou.xml").symlink_to(outside)
    _edit_scenario(folder, {"routes": where.format(outside=outside)})
    _one_line_error(capsys, main(["build-nets", str(folder)]), "routes:",
                    "is outside the scenario folder")


# ------------------------------------------------------------------------ the bounded loader
def _alias_bomb(levels: int = 9, width: int = 10) -> str:
    """A 'billion laughs' list: ``width ** levels`` strings from a few hundred bytes."""
    lines = [f"[&l0 [{', '.join(['lol'] * width)}]"]
    lines += [f", &l{i} [{', '.join([f'*l{i - 1}'] * width)}]" for i in range(1, levels)]
    return "".join(lines) + "]"


def test_an_alias_bomb_is_refused_fast_and_small() -> None:
    text = _alias_bomb()
    assert len(text) < 1024
    tracemalloc.start()
    t0 = time.perf_counter()
    with pytest.raises(yaml.YAMLError, match=f"expands to more than {MAX_NODES} nodes"):
        load_yaml(text)
    seconds = time.perf_counter() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert seconds < 2.0 and peak < 20 * 2**20, (seconds, peak)


def test_an_alias_bomb_in_a_scenario_route_is_one_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = _scenario_copy(tmp_path)
    path = folder / "scenario.yaml"
    path.write_text(path.read_text().replace("route: [fwd]", f"route: {_alias_bomb()}"))
    t0 = time.perf_counter()
    _one_line_error(capsys, main(["build-nets", str(folder)]), str(path), "expands to more")
    assert time.perf_counter() - t0 < 5.0
    with pytest.raises(ScenarioError, match="expands to more"):
        gym.make("gps_sumo/Scenario-v0", scenario=str(folder))


@pytest.mark.parametrize(("text", "needle"), [
    (f"env: {{ego: {{route: {_alias_bomb()}}}}}\n", "expands to more than"),
    ("gps: " + "[" * 5000 + "]" * 5000 + "\n", f"nests deeper than {MAX_DEPTH}"),
    ("gps: " + "{a: " * 5000 + "1" + "}" * 5000 + "\n", f"nests deeper than {MAX_DEPTH}"),
    ("gps: &a [*a]\n", "recursive alias"),
    ("gps: {kl_step: 0.1}\ngps: {kl_step: 0.2}\n", "duplicate key 'gps'"),
    ("gps: {kl_step: 0.1, kl_step: 0.2}\n", "duplicate key 'kl_step'"),
])
def test_hostile_config_file_is_one_line(text: str, needle: str, tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "c.yaml"
    path.write_text(text)
    code = main(["train", "--config", str(path), "--out", str(tmp_path / "runs")])
    _one_line_error(capsys, code, str(path), needle)
    assert not (tmp_path / "runs").exists()


def test_deep_nesting_in_a_set_value_is_one_line(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["train", "--set", "gps.global_hidden=" + "[" * 3000 + "]" * 3000,
                 "--out", str(tmp_path / "runs")])
    _one_line_error(capsys, code, "--set gps.global_hidden", "nests deeper")


def test_duplicate_keys_in_a_scenario_and_a_sweep_are_errors(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = _scenario_copy(tmp_path)
    path = folder / "scenario.yaml"
    path.write_text(path.read_text() + "routes: other.rou.xml\n")
    _one_line_error(capsys, main(["build-nets", str(folder)]), str(path), "duplicate key")
    sweep = tmp_path / "s.yaml"
    sweep.write_text("runs: [{algo: cem}]\nruns: [{algo: gps}]\n")
    _one_line_error(capsys, main(["sweep", str(sweep)]), str(sweep), "duplicate key 'runs'")


def test_the_bounded_loader_reads_every_shipped_yaml_as_before() -> None:
    """Ground truth: the project's own configs, sweeps and scenarios load to what the plain
    loader (same YAML 1.2 numbers, no bounds) gives."""
    files = [*REPO.glob("configs/**/*.yaml"), *REPO.glob("sweeps/*.yaml"),
             *REPO.glob("sumo_nets/*/scenario.yaml")]
    assert len(files) >= 10
    for path in files:
        text = path.read_text(encoding="utf-8")
        assert load_yaml(text) == yaml.load(text, Loader=NumberLoader), path


def test_aliases_and_merge_keys_within_the_bounds_are_kept() -> None:
    text = ("base: &b {x: 1, y: 2}\nmine: {<<: *b, x: 3}\n"
            "row: &r [" + ", ".join(["0.5"] * 300) + "]\n"
            "table: [" + ", ".join(["*r"] * 300) + "]\n")
    data = load_yaml(text)  # 300 x 300 = 90000 expanded nodes: under the cap
    assert data["mine"] == {"x": 3, "y": 2}
    assert np.asarray(data["table"]).shape == (300, 300) and data["table"][299][299] == 0.5
    nested = "[" * (MAX_DEPTH - 1) + "]" * (MAX_DEPTH - 1)
    depth, node = 0, load_yaml(nested)
    while isinstance(node, list):
        depth, node = depth + 1, node[0] if node else None
    assert depth == MAX_DEPTH - 1


def test_non_utf8_and_oversized_files_are_one_line(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_bytes(b"gps: {kl_step: 0.1}\n# caf\xe9\n")
    code = main(["train", "--config", str(bad), "--out", str(tmp_path / "runs")])
    _one_line_error(capsys, code, str(bad), "not UTF-8")
    _one_line_error(capsys, main(["sweep", str(bad)]), str(bad), "not UTF-8")
    folder = _scenario_copy(tmp_path)
    yaml_path = folder / "scenario.yaml"
    yaml_path.write_bytes(yaml_path.read_bytes().replace(b"A straight", b"A str\xffaight"))
    _one_line_error(capsys, main(["build-nets", str(folder)]), str(yaml_path), "not UTF-8")
    big = tmp_path / "big.yaml"
    with big.open("wb") as f:
        f.truncate(MAX_FILE_BYTES + 1)
    _one_line_error(capsys, main(["sweep", str(big)]), str(big), "larger than")


# ------------------------------------------------------------------------------ run folders
def _fake_run(root: Path, seed: int, cost: list[float]) -> Path:
    run = create_run_folder(root, "merge", "gps", seed, False)
    write_run_files(run, {"scenario": "merge", "obstacle": False, "algo": "gps", "seed": seed},
                    ["gps-sumo", "train"])
    with MetricsWriter(run / "metrics.csv", list(REQUIRED_COLUMNS)) as w:
        for k, c in enumerate(cost):
            w.write({"env_steps": 100 * (k + 1), "cost_mean": c, "cost_std": 0.0, "wall_s": 1})
    return run


def test_plot_of_a_folder_with_a_bad_run_plots_the_others_and_lists_it(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good = [_fake_run(tmp_path / "runs", s, [10.0 + s, 5.0 + s]) for s in (0, 1)]
    bad_config = _fake_run(tmp_path / "runs", 2, [1.0, 1.0])
    (bad_config / "config.yaml").write_bytes(b"algo: gps\nseed: 2\nscenario: \xff\n")
    bad_metrics = _fake_run(tmp_path / "runs", 3, [1.0, 1.0])
    (bad_metrics / "metrics.csv").write_bytes(b"env_steps,cost_mean,cost_std,wall_s\n\xfe1,2\n")
    out = tmp_path / "fig" / "curves.png"
    code = main(["plot", str(tmp_path / "runs"), "-o", str(out)])
    captured = capsys.readouterr()
    assert code == 1 and "Traceback" not in captured.err
    assert str(bad_config / "config.yaml") in captured.err
    assert str(bad_metrics / "metrics.csv") in captured.err
    assert "2 run(s) skipped" in captured.err
    rows = out.with_suffix(".csv").read_text().splitlines()[1:]
    assert [float(r.split(",")[3]) for r in rows] == [10.5, 5.5]  # the mean of the good two
    assert all(r.endswith(",2") for r in rows) and len(good) == 2
    code = main(["plot", str(bad_config), "-o", str(tmp_path / "only.png")])
    _one_line_error(capsys, code, "no run folders", "skipped 1", "not UTF-8")


def test_plot_never_writes_over_a_run_s_own_files(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    run = _fake_run(tmp_path / "runs", 0, [3.0, 2.0])
    before = {p.name: p.read_bytes() for p in run.iterdir() if p.is_file() and not p.is_symlink()}
    (run / "sub").mkdir()
    (run / "sub" / "command.csv").write_text("my notes\n")
    (run / "learning_curve.png").symlink_to(run / "metrics.csv")
    for target in (run / "metrics.png", run / "metrics.pdf", run / "sub" / "command.svg",
                   run / "learning_curve.png"):
        _one_line_error(capsys, main(["plot", str(run), "-o", str(target)]),
                        "the plot never writes over a run's files")
    assert {p.name: p.read_bytes() for p in run.iterdir()
            if p.is_file() and not p.is_symlink()} == before
    assert (run / "sub" / "command.csv").read_text() == "my notes\n"
    (run / "learning_curve.png").unlink()
    # a new name in the run folder, and an earlier plot there, are fine (train --plot)
    for _ in range(2):
        assert main(["plot", str(run), "-o", str(run / "learning_curve.png")]) == 0
    assert (run / "learning_curve.png").read_bytes()[:4] == b"\x89PNG"
    assert (run / "metrics.csv").read_bytes() == before["metrics.csv"]


@pytest.mark.parametrize("name", ["x.txt", "x.csv", "x", "x.jpeg"])
def test_plot_output_must_be_an_image_format(name: str, tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    run = _fake_run(tmp_path / "runs", 0, [3.0, 2.0])
    _one_line_error(capsys, main(["plot", str(run), "-o", str(tmp_path / name)]),
                    "must end in .png, .pdf, .svg")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs"]


def test_plot_filesystem_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    run = _fake_run(tmp_path / "runs", 0, [3.0, 2.0])
    (tmp_path / "afile").write_text("")
    _one_line_error(capsys, main(["plot", str(run), "-o", str(tmp_path / "afile" / "x.png")]),
                    "cannot write the plot")
    from gps_sumo.experiment import plot

    for code in (errno.ENOSPC, errno.EFBIG, errno.EROFS):
        def full(path: Path, data: bytes, code: int = code) -> None:
            raise OSError(code, __import__("os").strerror(code))

        monkeypatch.setattr(plot, "atomic_write_bytes", full)
        _one_line_error(capsys, main(["plot", str(run), "-o", str(tmp_path / "x.png")]),
                        "cannot write the plot", __import__("os").strerror(code))


def test_a_lock_that_is_a_folder_or_a_link_is_one_line(tmp_path: Path) -> None:
    run = tmp_path / "run"
    (run / ".lock").mkdir(parents=True)
    with pytest.raises(GpsSumoError, match=r"\.lock: is a folder, not a lock file"):
        RunLock(run)
    outside = tmp_path / "outside.txt"
    outside.write_text("precious\n")
    (run / ".lock").rmdir()
    (run / ".lock").symlink_to(outside)
    with pytest.raises(GpsSumoError, match="is a symbolic link"):
        RunLock(run)
    assert outside.read_text() == "precious\n"


# -------------------------------------------------------------------------------- sweeps
def _sweep_file(tmp_path: Path, out: Path) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(f"out: {out}\nruns: [{{algo: cem, steps: 200}}]\n")
    return path


def test_a_sweep_leaves_a_foreign_folder_alone_and_lists_it(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from gps_sumo.experiment.sweep import plan

    out = tmp_path / "sweep"
    path = _sweep_file(tmp_path, out)
    (job,), _ = plan(path)
    job.run_dir.mkdir(parents=True)
    (job.run_dir / "notes.txt").write_text("my notes\n")
    assert main(["sweep", str(path), "--workers", "1"]) == 1
    err = capsys.readouterr().err
    assert "sweep: 0 of 1 runs ok; failed: #0" in err and "was not made by a sweep" in err
    assert (job.run_dir / "notes.txt").read_text() == "my notes\n"
    assert sorted(p.name for p in job.run_dir.iterdir()) == ["notes.txt"]


def test_a_sweep_clears_only_its_own_leftover_and_never_one_in_use(tmp_path: Path) -> None:
    from gps_sumo.experiment.sweep import _clear_own_leftover, _write_marker, marker_of

    run = tmp_path / "out" / "straight" / "cem" / "seed0"
    _write_marker(run)
    run.mkdir()
    (run / "metrics.csv").write_text("env_steps\n")
    assert marker_of(run).is_file()
    lock = RunLock(run)  # another sweep training in it right now
    try:
        with pytest.raises(GpsSumoError, match="run in use by PID"):
            _clear_own_leftover(run)
        assert (run / "metrics.csv").is_file()
    finally:
        lock.release()
    (run / ".lock").unlink()
    (run / ".lock").mkdir()
    with pytest.raises(GpsSumoError, match="is a folder"):
        _clear_own_leftover(run)
    assert (run / "metrics.csv").is_file()
    (run / ".lock").rmdir()
    for name in ("checkpoint.pkl", "checkpoint.npz"):  # any checkpoint format keeps a run
        (run / name).write_bytes(b"a run to resume\n")
        with pytest.raises(GpsSumoError, match=f"holds {name}; left as it is"):
            _clear_own_leftover(run)
        assert (run / name).read_bytes() == b"a run to resume\n"
        (run / name).unlink()
    _clear_own_leftover(run)  # its own, not in use: cleared to start again
    assert not run.exists()


@pytest.mark.parametrize(("text", "needle"), [
    ("out: [1, 2]\nruns: [{algo: cem}]\n", "out: must be a folder path (a string), got [1, 2]"),
    ("out: {a: 1}\nruns: [{algo: cem}]\n", "out: must be a folder path"),
])
def test_sweep_out_must_be_a_path(text: str, needle: str, tmp_path: Path,
                                  capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(text)
    _one_line_error(capsys, main(["sweep", str(path)]), str(path), needle)


def test_a_sweep_out_that_is_a_file_is_one_line(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    from gps_sumo.experiment.sweep import _write_marker

    (tmp_path / "afile").write_text("mine\n")
    path = _sweep_file(tmp_path, tmp_path / "afile")
    _one_line_error(capsys, main(["sweep", str(path)]), "the sweep's out is a file")
    _one_line_error(capsys, main(["sweep", str(_sweep_file(tmp_path, tmp_path / "x")), "--out",
                                  str(tmp_path / "afile")]), "the sweep's out is a file")
    with pytest.raises(GpsSumoError, match="cannot create the run's folder"):
        _write_marker(tmp_path / "afile" / "straight" / "cem" / "seed0")
    assert (tmp_path / "afile").read_text() == "mine\n"


def test_a_ray_address_that_refuses_authentication_is_one_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(**kwargs: object) -> None:
        raise ConnectionError("Authentication failed: the cluster refused the token\nmore")

    fake = types.SimpleNamespace(is_initialized=lambda: False, init=refuse)
    monkeypatch.setitem(sys.modules, "ray", fake)
    code = main(["sweep", str(_sweep_file(tmp_path, tmp_path / "out")), "--backend", "ray",
                 "--address", "ray://10.0.0.1:10001"])
    _one_line_error(capsys, code, "--address ray://10.0.0.1:10001: cannot connect",
                    "Authentication failed")
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------------------- edge cases
@pytest.mark.parametrize(("argv", "needle"), [
    (["oracle", "--seed", "-1"], "--seed: must be in [0, 2147483647], got -1"),
    (["oracle", "--seed", "2147483648"], "--seed: must be in [0, 2147483647]"),
    (["new-scenario", "/proc/gps-sumo-test"], "/proc/gps-sumo-test: cannot write"),
])
def test_edge_cases_are_one_line(argv: list[str], needle: str,
                                 capsys: pytest.CaptureFixture[str]) -> None:
    _one_line_error(capsys, main(argv), needle)


def test_tensorboard_onto_a_file_leaves_no_run_folder(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "tb").write_text("")
    code = main(["train", "--algo", "cem", "--steps", "1", "--out", str(tmp_path / "runs"),
                 "--tensorboard", str(tmp_path / "tb")])
    _one_line_error(capsys, code, "--tensorboard", "is a file, not a folder")
    code = main(["train", "--algo", "cem", "--steps", "1", "--out", str(tmp_path / "runs"),
                 "--tensorboard", str(tmp_path / "tb" / "sub")])
    _one_line_error(capsys, code, "--tensorboard", "cannot create the folder")
    assert not (tmp_path / "runs").exists()


def test_new_scenario_onto_a_file_or_a_long_name_is_one_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "afile").write_text("mine\n")
    _one_line_error(capsys, main(["new-scenario", str(tmp_path / "afile")]),
                    "is a file, not a folder")
    _one_line_error(capsys, main(["new-scenario", str(tmp_path / "afile" / "sub")]),
                    "cannot write a scenario folder there")
    _one_line_error(capsys, main(["new-scenario", str(tmp_path / ("a" * 300))]),
                    "cannot write a scenario folder there", "File name too long")
    assert (tmp_path / "afile").read_text() == "mine\n"


def test_a_300_character_scenario_name_is_one_line(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    folder = _scenario_copy(tmp_path)
    _edit_scenario(folder, {"name": "n" * 300})
    _one_line_error(capsys, main(["build-nets", str(folder)]),
                    "name: must be 1 to 100 characters, got 300")
    _one_line_error(capsys, main(["train", "--scenario", str(folder), "--out",
                                  str(tmp_path / "runs")]), "name: must be 1 to 100")
    assert not (tmp_path / "runs").exists() and not (folder / ".build").exists()


@pytest.mark.parametrize("scenario", [42, 4.5, b"straight", [], [1], {"a": 1}])
def test_scenario_v0_with_a_non_path_is_a_config_error(scenario: object) -> None:
    with pytest.raises(ConfigError, match="scenario: must be a built-in name or a scenario"):
        gym.make("gps_sumo/Scenario-v0", scenario=scenario)


@pytest.mark.sumo
def test_render_after_close_is_an_env_state_error() -> None:
    env = gym.make("gps_sumo/Straight-v0", render_mode="rgb_array")
    env.reset(seed=0)
    assert env.render().shape == (480, 480, 3)
    env.close()
    with pytest.raises(EnvStateError, match=r"render\(\) called after close\(\)"):
        env.render()
    env.reset(seed=0)  # a reset after close starts SUMO again: render works again
    assert env.render().shape == (480, 480, 3)
    env.close()


def _cli(*argv: str, cwd: Path | None = None) -> list[str]:
    return [sys.executable, "-m", "gps_sumo.cli", *argv]


@pytest.mark.sumo
def test_a_closed_stdout_is_exit_141_without_a_traceback(tmp_path: Path) -> None:
    """``build-nets | head -1`` and ``train ... | head -0``: the reader is gone before the
    command prints; the command still does its work, then stops quietly."""
    for argv in (["build-nets"], ["train", "--algo", "cem", "--steps", "1", "--out",
                                  str(tmp_path / "runs")]):
        proc = subprocess.Popen(_cli(*argv), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                cwd=REPO)
        assert proc.stdout is not None and proc.stderr is not None
        proc.stdout.close()  # head -0
        err = proc.stderr.read().decode()
        code = proc.wait(timeout=300)
        assert code == BROKEN_PIPE_EXIT_CODE, err
        assert "Traceback" not in err and "BrokenPipeError" not in err, err
    assert len(list((tmp_path / "runs").glob("*/*/*/metrics.csv"))) == 1  # trained all the same


# ------------------------------------------------------------ a real run, copied per test
@pytest.fixture(scope="module")
def trained_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A finished one-round CEM run on straight (a few seconds)."""
    root = tmp_path_factory.mktemp("trained")
    assert main(["train", "--algo", "cem", "--steps", "1", "--out", str(root)]) == 0
    (run,) = [p.parent for p in root.glob("*/*/*/config.yaml")]
    return run


def _copy_run(run: Path, tmp_path: Path) -> Path:
    dest = tmp_path / "runs" / run.name
    shutil.copytree(run, dest, ignore=shutil.ignore_patterns(".lock"))
    return dest


@pytest.mark.sumo
def test_resume_rebuilds_a_metrics_file_that_is_not_utf8(
        trained_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = _copy_run(trained_run, tmp_path)
    rows = (run / "metrics.csv").read_text().splitlines()
    assert len(rows) == 3  # header, row 0, round 1
    (run / "metrics.csv").write_bytes(b"env_steps,cost_mean\n\xff\xfe garbage\n")
    assert main(["train", "--resume", str(run), "--steps", "400"]) == 0
    err = capsys.readouterr().err
    assert "unreadable; rebuilt its 2 rows" in err and "Traceback" not in err
    lines = (run / "metrics.csv").read_text().splitlines()
    assert lines[:3] == rows and len(lines) == 4  # the same rows back, then the new round


@pytest.mark.sumo
def test_resume_of_a_run_whose_lock_is_a_folder_is_one_line(
        trained_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = _copy_run(trained_run, tmp_path)
    (run / ".lock").mkdir()
    metrics = (run / "metrics.csv").read_bytes()
    _one_line_error(capsys, main(["train", "--resume", str(run), "--steps", "400"]),
                    ".lock: is a folder, not a lock file")
    assert (run / "metrics.csv").read_bytes() == metrics and (run / ".lock").is_dir()


@pytest.mark.sumo
def test_replay_record_filesystem_errors_are_one_line(
        trained_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    import os

    from gps_sumo.experiment import replay

    run = _copy_run(trained_run, tmp_path)
    (run / "replay").write_text("a file where the recordings go\n")
    _one_line_error(capsys, main(["replay", str(run), "--record"]), "cannot record the episode")
    (run / "replay").unlink()
    for code in (errno.ENOSPC, errno.EFBIG, errno.EROFS):
        def full(*args: object, code: int = code) -> None:
            raise OSError(code, os.strerror(code))

        monkeypatch.setattr(replay, "package_recording", full)
        _one_line_error(capsys, main(["replay", str(run), "--record"]),
                        "episode0: cannot record the episode", os.strerror(code))


@pytest.mark.sumo
def test_eval_video_filesystem_errors_are_one_line(
        trained_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    import os

    pytest.importorskip("moviepy")
    from moviepy.video.io.ImageSequenceClip import ImageSequenceClip

    (tmp_path / "afile").write_text("")
    _one_line_error(capsys, main(["eval", str(trained_run), "--episodes", "1", "--video",
                                  str(tmp_path / "afile" / "videos")]),
                    "--video", "is not a folder")

    def full(self: object, *args: object, **kwargs: object) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(ImageSequenceClip, "write_videofile", full)
    _one_line_error(capsys, main(["eval", str(trained_run), "--episodes", "1", "--video",
                                  str(tmp_path / "videos")]),
                    "cannot write the videos", os.strerror(errno.ENOSPC))


@pytest.mark.sumo
def test_a_run_config_that_is_not_utf8_is_one_line(
        trained_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = _copy_run(trained_run, tmp_path)
    config = run / "config.yaml"
    config.write_bytes(config.read_bytes().replace(b"algo: cem", b"algo: c\xe9m"))
    for argv in (["eval", str(run)], ["replay", str(run), "--fcd", str(tmp_path / "f.xml")],
                 ["train", "--resume", str(run)], ["plot", str(run), "-o",
                                                    str(tmp_path / "p.png")]):
        _one_line_error(capsys, main(argv), str(config), "not UTF-8")
    assert not (tmp_path / "f.xml").exists() and not (tmp_path / "p.png").exists()


@pytest.mark.parametrize("doctype", [
    '<!DOCTYPE edges SYSTEM "{victim}">',
    '<!DOCTYPE edges [<!ENTITY leak SYSTEM "file://{victim}">]>',
    '<!DOCTYPE edges [<!ENTITY speed "13.9">]>',
])
def test_scenario_xml_with_a_document_type_is_refused(
        doctype: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """netconvert and SUMO would resolve what the DTD names (a local file, a URL)."""
    victim = tmp_path / "secret.txt"
    victim.write_text("secret\n")
    folder = _scenario_copy(tmp_path)
    edges = folder / "straight.edg.xml"
    text = edges.read_text()
    head, sep, body = text.partition("?>")
    edges.write_text(head + sep + "\n" + doctype.format(victim=victim) + body)
    _one_line_error(capsys, main(["build-nets", str(folder)]), str(edges),
                    "declares a document type")
    assert not (folder / ".build").exists()
