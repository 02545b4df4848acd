"""The method registry: every comparison reads it, a new method is one entry."""

import json

import pytest

from gollum.envs import DEFAULT_ROBOT, make_env
from gollum.experiments import methods
from gollum.experiments.compare import run_comparison, table
from gollum.experiments.methods import METHODS, Episodes, Method, method
from gollum.rewards import GRAVITY


def test_every_method_has_what_the_comparisons_need():
    assert list(METHODS) == ["gollum", "cpg-rbf", "ppo", "droq"]
    for m in METHODS.values():
        assert m.display and m.controller and m.paper and m.cpu_minutes > 0
        assert all(len(values) >= 1 for values in m.grid.values())
    with pytest.raises(ValueError, match="unknown method 'sac'; choose from"):
        method("sac")


def test_a_new_method_is_one_registry_entry(tmp_path, monkeypatch):
    def train(seed, episodes, save, settings, env_id):
        save.mkdir(parents=True, exist_ok=True)
        (save / "constant.txt").write_text(env_id)
        power = 10.0 * (1 + seed)  # seed 0: 10 W, seed 1: 20 W
        return Episodes([settings.get("speed", 3.0) + seed] * episodes, [power] * episodes)

    toy = Method("constant", "Constant", "constant.txt", train, None, {"speed": (3.0,)}, "—", 0.01)
    monkeypatch.setitem(METHODS, "constant", toy)
    out = tmp_path / "compare.json"
    result = run_comparison(("gollum", "constant"), 2, 3, 1, out, settings={"constant": {}})
    assert result["speed_cm_s"]["constant"]["3"]["mean"] == pytest.approx(3.5)
    # energy at the last mark: P̄ = 15 W, CoT = P̄ / (m g v̄), v̄ = 3.5 cm/s
    assert result["power_w"]["constant"] == pytest.approx(15.0)
    mass = make_env(DEFAULT_ROBOT).unwrapped.mass
    assert result["cot"]["constant"] == pytest.approx(15.0 / (mass * GRAVITY * 0.035))
    assert result["power_w"]["gollum"] > 0 and result["mass_kg"] == pytest.approx(mass)
    assert "15.0" in table(result).splitlines()[-1]
    assert (tmp_path / "compare_controllers" / "constant_seed1" / "constant.txt").exists()
    assert json.loads(out.read_text())["seeds_per_method"]["constant"] == [0, 1]
    from gollum.experiments.tuning import trials

    assert trials("constant") == [{"speed": 3.0}]
    assert methods.method("constant") is toy


def test_a_stopped_comparison_resumes_and_new_settings_rerun(tmp_path, monkeypatch):
    log = tmp_path / "trained.txt"  # the runs may train in worker processes

    def train(seed, episodes, save, settings, env_id):
        with log.open("a") as f:
            f.write(f"{seed} {settings.get('speed', 3.0)}\n")
        return Episodes([settings.get("speed", 3.0)] * episodes, [1.0] * episodes)

    def trained():
        return [
            (int(a), float(b)) for a, b in (line.split() for line in log.read_text().splitlines())
        ]

    toy = Method("constant", "Constant", "c.txt", train, None, {"speed": (3.0,)}, "—", 0.01)
    monkeypatch.setitem(METHODS, "constant", toy)
    out = tmp_path / "compare.json"
    run_comparison(("constant",), 2, 3, 1, out)
    result = run_comparison(("constant",), 3, 3, 1, out)  # seeds 0, 1 kept
    assert trained() == [(0, 3.0), (1, 3.0), (2, 3.0)] and result["seeds"] == 3
    run_comparison(("constant",), 3, 3, 1, out, settings={"constant": {"speed": 4.0}})
    assert trained()[3:] == [(0, 4.0), (1, 4.0), (2, 4.0)], "other settings: every seed again"
    run_comparison(("constant",), 1, 3, 1, out, settings={"constant": {"speed": 4.0}}, rerun=True)
    assert trained()[6:] == [(0, 4.0)]
    held = out.read_text()
    with pytest.raises(ValueError, match="holds results of 3 episodes on gollum/MORF-v0"):
        run_comparison(("constant",), 1, 3, 1, out, env_id="gollum/Ant-v0")
    with pytest.raises(ValueError, match="writing 4 episodes on gollum/MORF-v0 there"):
        run_comparison(("constant",), 1, 4, 1, out)
    assert out.read_text() == held and len(trained()) == 7, "refused before anything ran"
    other_robot = run_comparison(
        ("constant",), 1, 3, 1, tmp_path / "ant.json", env_id="gollum/Ant-v0"
    )
    assert other_robot["env_id"] == "gollum/Ant-v0" and trained()[7:] == [(0, 3.0)]


def test_a_search_of_another_budget_is_refused_never_dropped(tmp_path, monkeypatch):
    from gollum.experiments.tuning import tune

    def train(seed, episodes, save, settings, env_id):
        return Episodes([settings["speed"]] * episodes, [1.0] * episodes)

    toy = Method("constant", "Constant", "c.txt", train, None, {"speed": (3.0,)}, "—", 0.01)
    monkeypatch.setitem(METHODS, "constant", toy)
    out = tmp_path / "tune.json"
    tune(("constant",), (100,), 3, 1, out)
    held = out.read_text()
    with pytest.raises(ValueError, match="holds results of 3 episodes"):
        tune(("constant",), (100,), 5, 1, out)
    out.with_name("list.json").write_text("[1, 2]")
    with pytest.raises(ValueError, match="list.json: not a results file"):
        tune(("constant",), (100,), 3, 1, out.with_name("list.json"))
    assert out.read_text() == held


def test_a_run_recorded_without_power_is_run_again(tmp_path, monkeypatch):
    """Kept runs without a power curve (from before power was recorded) run
    again; each stays in the JSON until replaced, and a rerun stopped
    halfway keeps the power it already recorded."""
    log = tmp_path / "trained.txt"

    def train(seed, episodes, save, settings, env_id):
        if (tmp_path / "stop").exists() and seed == 1:
            raise RuntimeError("stopped")  # while seed 1 runs again
        with log.open("a") as f:
            f.write(f"{seed}\n")
        return Episodes([3.0 + seed] * episodes, [2.0] * episodes)

    toy = Method("constant", "Constant", "c.txt", train, None, {"speed": (3.0,)}, "—", 0.01)
    monkeypatch.setitem(METHODS, "constant", toy)
    out = tmp_path / "compare.json"
    run_comparison(("constant",), 2, 3, 1, out)
    old = json.loads(out.read_text())
    del old["power_curves"]["constant"]  # both seeds as written before power was recorded
    out.write_text(json.dumps(old))
    (tmp_path / "stop").touch()
    with pytest.raises(RuntimeError, match="stopped"):
        run_comparison(("constant",), 2, 3, 1, out)
    kept = json.loads(out.read_text())
    assert kept["seeds_per_method"]["constant"] == [0, 1], "seed 1 kept until replaced"
    assert list(kept["power_curves"]["constant"]) == ["0"] and not kept["power_w"]
    (tmp_path / "stop").unlink()
    result = run_comparison(("constant",), 2, 3, 1, out)
    assert log.read_text().split() == ["0", "1", "0", "1"], "seed 0 not a third time"
    assert result["power_w"]["constant"] == pytest.approx(2.0)


def _meanwhile(code):
    """Run ``code`` in another Python process, as a second comparison would."""
    import subprocess
    import sys

    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)


def test_comparisons_writing_one_file_at_once_keep_each_others_runs(tmp_path, monkeypatch):
    out = tmp_path / "compare.json"

    def train(seed, episodes, save, settings, env_id):
        if seed == 0:  # another process finishes its comparison while this one trains
            _meanwhile(
                "from pathlib import Path; from gollum.experiments.compare import run_comparison;"
                f"run_comparison(('cpg-rbf',), 1, 3, 1, Path({str(out)!r}))"
            )
        return Episodes([3.0 + seed] * episodes, [1.0] * episodes)

    toy = Method("constant", "Constant", "c.txt", train, None, {"speed": (3.0,)}, "—", 0.01)
    monkeypatch.setitem(METHODS, "constant", toy)
    result = run_comparison(("constant",), 2, 3, 1, out)
    assert result["seeds_per_method"] == {"cpg-rbf": [0], "constant": [0, 1]}
    assert json.loads(out.read_text())["seeds_per_method"] == result["seeds_per_method"]


def test_searches_writing_one_file_at_once_keep_each_others_trials(tmp_path, monkeypatch):
    from gollum.experiments.tuning import tune

    out = tmp_path / "tune.json"

    def train(seed, episodes, save, settings, env_id):
        if settings["speed"] == 3.0:
            _meanwhile(
                "from pathlib import Path; from gollum.experiments.tuning import tune;"
                f"tune(('cpg-rbf',), (100,), 3, 1, Path({str(out)!r}))"
            )
        return Episodes([settings["speed"]] * episodes, [1.0] * episodes)

    toy = Method("constant", "Constant", "c.txt", train, None, {"speed": (3.0, 4.0)}, "—", 0.01)
    monkeypatch.setitem(METHODS, "constant", toy)
    result = tune(("constant",), (100,), 3, 1, out)
    on_disk = json.loads(out.read_text())["methods"]
    assert set(result["methods"]) == set(on_disk) == {"constant", "cpg-rbf"}
    assert len(on_disk["cpg-rbf"]["trials"]) == 4 and on_disk["cpg-rbf"]["complete"]
    assert on_disk["constant"]["chosen"] == {"speed": 4.0}


def test_a_tuning_run_recorded_without_power_is_run_again(tmp_path, monkeypatch):
    """A trial's seed scored before power was recorded runs again (and only
    that one), so every tuning table gets its power column."""
    from gollum.experiments.tuning import tune

    log = tmp_path / "trained.txt"

    def train(seed, episodes, save, settings, env_id):
        with log.open("a") as f:  # the runs may train in worker processes
            f.write(f"{seed}:{settings['speed']}\n")
        return Episodes([settings["speed"]] * episodes, [2.0 * settings["speed"]] * episodes)

    toy = Method("constant", "Constant", "c.txt", train, None, {"speed": (3.0, 4.0)}, "—", 0.01)
    monkeypatch.setitem(METHODS, "constant", toy)
    out = tmp_path / "tune.json"
    tune(("constant",), (100, 101), 3, 1, out)
    old = json.loads(out.read_text())
    del old["methods"]["constant"]["trials"][1]["last_power_w"]["101"]  # as written before
    out.write_text(json.dumps(old))
    result = tune(("constant",), (100, 101), 3, 1, out)
    assert log.read_text().split()[4:] == ["101:4.0"], "only the run without power again"
    powers = [t["power_w"] for t in result["methods"]["constant"]["trials"]]
    assert powers == pytest.approx([6.0, 8.0]) and result["methods"]["constant"]["complete"]
