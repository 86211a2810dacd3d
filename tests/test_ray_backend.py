"""The bench scripts' job pool (``bench/common.run_pool``) runs on the sweep runner of
``gps-sumo sweep``: the same tiny GPS and CEM jobs through the local pool and through a small real
local Ray (``ray.init(num_cpus=2)``, started by the runner itself as ``--backend ray`` without an
address does) store identical config.yaml files, the same metrics apart from timings (same seed,
same costs) and the same held-out evaluation; a second call skips them. Without the ``ray``
package the backend fails with one line. ``bench/paper_comparison.py``'s default plan is the
sweep file ``sweeps/paper_comparison.yaml``."""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "bench"))

import common  # noqa: E402
import jobs  # noqa: E402


def _jobs(base: Path) -> list[jobs.Job]:
    return [
        jobs.Job("gps", "straight", False, 0, 100, base / "results" / "gps", ("eval.episodes=1",)),
        jobs.Job("cem", "straight", False, 0, 100, base / "results" / "cem"),
    ]


def _args(backend: str, force: bool = False) -> argparse.Namespace:
    return argparse.Namespace(jobs=2, force=force, backend=backend, ray_address=None)


def _metrics_without_timings(path: Path) -> list[dict[str, str]]:
    """metrics.csv rows without the wall-clock columns (``wall_s``, ``sample_s``, ...)."""
    with path.open(newline="") as f:
        return [{k: v for k, v in row.items() if not k.endswith("_s")} for row in csv.DictReader(f)]


@pytest.fixture
def ray_module(monkeypatch: pytest.MonkeyPatch):
    """The ray module (skip without it); Ray is shut down afterwards whatever happened."""
    ray = pytest.importorskip(
        "ray", reason="the 'ray' package is not installed (pip install 'gps-sumo[ray]')")
    pytest.importorskip("libsumo")
    monkeypatch.delenv("RAY_ADDRESS", raising=False)  # a local Ray, never someone's cluster
    if ray.is_initialized():
        ray.shutdown()
    yield ray
    if ray.is_initialized():
        ray.shutdown()


@pytest.mark.sumo
@pytest.mark.slow
def test_ray_backend_matches_local_backend(tmp_path: Path, ray_module, capsys) -> None:
    local_jobs, ray_jobs = _jobs(tmp_path / "local"), _jobs(tmp_path / "ray")
    failed = common.run_pool(local_jobs, _args("local"), tmp_path / "local" / "runs",
                             eval_episodes=1)
    assert failed == [], capsys.readouterr().err[-2000:]
    failed = common.run_pool(ray_jobs, _args("ray"), tmp_path / "ray" / "runs", eval_episodes=1)
    assert failed == [], capsys.readouterr().err[-2000:]
    assert "2 job(s) to run, 0 cached, 2 worker(s) on Ray" in capsys.readouterr().err
    assert not ray_module.is_initialized(), "the runner shuts down the Ray it started"

    for lj, rj in zip(local_jobs, ray_jobs, strict=True):
        assert (lj.dest / "config.yaml").read_bytes() == (rj.dest / "config.yaml").read_bytes()
        lm, rm = (_metrics_without_timings(j.dest / "metrics.csv") for j in (lj, rj))
        assert len(lm) >= 2 and lm == rm, rj.label
        assert [r["cost_mean"] for r in lm] == [r["cost_mean"] for r in rm]
        le, re_ = (json.loads((j.dest / jobs.EVAL_FILE).read_text()) for j in (lj, rj))
        assert le["cost_mean"] == re_["cost_mean"] and le["episodes"] == 1, rj.label
        info = json.loads((rj.dest / jobs.RUN_INFO_FILE).read_text())
        assert info["backend"] == "ray" and info["eval"] == "ok" and info["status"] == "done"
        assert info["command"].startswith("gps-sumo train")
        assert Path(info["source_run"]).is_dir(), "the run folder (checkpoint) is kept"
        assert sorted(p.name for p in rj.dest.iterdir()) == sorted(
            p.name for p in lj.dest.iterdir())
        assert not list(rj.dest.glob("checkpoint.*")), "no checkpoints in the stored results"
    assert not list((tmp_path / "ray" / "results").glob(".*tmp*")), "no temporary leftovers"

    # stored: nothing to run, Ray is not even started
    assert common.run_pool(ray_jobs, _args("ray"), tmp_path / "ray" / "runs",
                           eval_episodes=1) == []
    assert "0 job(s) to run, 2 cached" in capsys.readouterr().err
    assert not ray_module.is_initialized()


@pytest.mark.sumo
def test_a_stored_result_without_eval_is_evaluated_from_its_run_folder(
        tmp_path: Path, capsys) -> None:
    pytest.importorskip("libsumo")
    job = jobs.Job("gps", "straight", False, 0, 100, tmp_path / "results",
                   ("eval.episodes=1", "gps.global_policy=false"))
    runs = tmp_path / "runs"
    assert common.run_pool([job], _args("local"), runs) == []
    assert jobs.is_done(job.dest) and not (job.dest / jobs.EVAL_FILE).exists()
    metrics = (job.dest / "metrics.csv").read_bytes()
    info = json.loads((job.dest / jobs.RUN_INFO_FILE).read_text())
    assert common.run_pool([job], _args("local"), runs, eval_episodes=1) == []
    err = capsys.readouterr().err
    assert "1 job(s) to run, 0 cached" in err and "skipped" in err, err[-2000:]
    assert json.loads((job.dest / jobs.EVAL_FILE).read_text())["episodes"] == 1
    assert (job.dest / "metrics.csv").read_bytes() == metrics, "the run was not trained again"
    late = json.loads((job.dest / jobs.RUN_INFO_FILE).read_text())
    assert late["eval"] == "ok" and late["eval_episodes"] == 1
    assert late["process_wall_s"] == info["process_wall_s"], "what was stored is kept"


def test_ray_missing_is_one_clear_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("libsumo")
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    with pytest.raises(SystemExit) as exc:
        common.run_pool(_jobs(tmp_path), _args("ray"), tmp_path / "runs")
    assert str(exc.value) == "--backend ray needs the 'ray' package: pip install 'gps-sumo[ray]'"
    assert not (tmp_path / "results").exists()


def test_bench_scripts_take_the_backend_options() -> None:
    import gps_benchmark
    import paper_comparison

    args = paper_comparison.build_parser().parse_args(
        ["--backend", "ray", "--ray-address", "auto", "--jobs", "8"])
    assert (args.backend, args.ray_address, args.jobs) == ("ray", "auto", 8)
    assert paper_comparison.build_parser().parse_args([]).backend == "local"
    with pytest.raises(SystemExit):  # gps_benchmark builds its parser in main()
        gps_benchmark.main(["--backend", "nope"])


def test_the_comparison_plan_is_the_sweep_file() -> None:
    """The default comparison runs exactly the runs of sweeps/paper_comparison.yaml."""
    import paper_comparison

    from gps_sumo.experiment.sweep import load_sweep

    _, common_keys, entries = load_sweep(REPO / "sweeps" / "paper_comparison.yaml")
    assert common_keys == {}
    plan = paper_comparison.default_plan()
    bench = paper_comparison.make_jobs(plan, Path("results"), {})
    as_keys = sorted(tuple(sorted(job.entry().items())) for job in bench)
    assert as_keys == sorted(tuple(sorted(e.items())) for e in entries)
    assert len(bench) == 78
