"""Sweeps over seeds: the local pool and Ray give the same runs, and a
stopped sweep given its directory again keeps what finished and resumes the rest."""

import json

import pytest

from gollum.experiments.compare import run_comparison
from gollum.experiments.presets import default_config
from gollum.experiments.runner import run_dir_name, run_experiment
from gollum.faults import records_without_times
from gollum.learning.loop import advance, start
from gollum.runs import NETWORK

EPISODES = 6


@pytest.fixture(scope="module")
def ray():
    """One Ray session for this file's tests (started by the first sweep that
    asks for it, as `--backend ray` does), shut down after the last."""
    import ray  # the ray extra, which `make test` installs

    yield ray
    ray.shutdown()


def _seed_dirs(parent):
    return sorted(p for p in parent.iterdir() if (p / "records.csv").exists())


def test_ray_gives_the_runs_and_comparisons_of_the_local_pool(tmp_path, ray):
    def sweep(backend):
        parent = run_experiment(
            "flat", seeds=2, workers=2, episodes=EPISODES, out=tmp_path / backend, backend=backend
        )
        out = tmp_path / f"compare_{backend}.json"
        run_comparison(("gollum", "cpg-rbf"), 2, 10, 2, out, backend=backend)
        return _seed_dirs(parent), json.loads(out.read_text())["curves"]

    local_runs, local_curves = sweep("local")
    ray_runs, ray_curves = sweep("ray")
    assert len(local_runs) == len(ray_runs) == 2
    for x, y in zip(local_runs, ray_runs, strict=True):
        assert records_without_times(x) == records_without_times(y)
    assert local_curves == ray_curves


def test_a_stopped_sweep_keeps_finished_runs_and_resumes_the_others(tmp_path):
    parent = tmp_path / "flat__none__sweep"
    whole = run_experiment("flat", seeds=3, workers=2, episodes=EPISODES, out=tmp_path / "whole")
    # the state a stop leaves: seed 0 finished, seed 1 half-way, seed 2 not started
    run_experiment("flat", seeds=1, workers=1, episodes=EPISODES, out=parent)
    done = _seed_dirs(parent)[0]
    finished_at = (done / NETWORK).stat().st_mtime_ns
    config = default_config("flat", seed=1, episodes=EPISODES)
    half = start(config, parent / run_dir_name("flat", "none", 1, "sweep", config.env_id))
    advance(half, until=3, progress=False)
    half.close()
    run_experiment("flat", seeds=3, workers=2, episodes=EPISODES, out=parent)
    assert (done / NETWORK).stat().st_mtime_ns == finished_at, "a finished run was redone"
    for x, y in zip(_seed_dirs(whole), _seed_dirs(parent), strict=True):
        assert records_without_times(x) == records_without_times(y)


def test_the_grid_on_ray_tune_scores_as_on_the_pool(tmp_path, ray):
    from gollum.experiments.tuning import tune

    budget = (("gollum", "cpg-rbf"), (100,), 6, 2)
    local = tune(*budget, out=tmp_path / "local.json")
    on_tune = tune(*budget, out=tmp_path / "ray.json", backend="ray")
    for m in ("gollum", "cpg-rbf"):
        a, b = local["methods"][m], on_tune["methods"][m]
        assert a["chosen"] == b["chosen"] and a["complete"] and b["complete"]
        assert [t["last_speeds"] for t in a["trials"]] == [t["last_speeds"] for t in b["trials"]]
