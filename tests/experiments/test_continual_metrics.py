"""Continual-learning metrics on hand-made evaluation matrices and records."""

import numpy as np
import pytest

from gollum.envs.conditions import Condition, Schedule
from gollum.experiments import continual as cl
from gollum.learning import Evaluation, Evaluations
from gollum.runs import Records

A, B = Condition(), Condition(command="backward")
ABA = Schedule(((0, A), (10, B), (20, A)), 30)


def evaluations(rewards, selected=None, owners=None):
    rows = [
        [Evaluation(r, 100 * r, s) for r, s in zip(row, sel, strict=True)]
        for row, sel in zip(
            rewards, selected or [[(1.0,)] * len(rewards[0])] * len(rewards), strict=True
        )
    ]
    owners = owners or [[0] * len(rewards[0])] * len(rewards)
    return Evaluations([A, B], [10, 20, 30][: len(rewards)], rows, owners)


def records(events, speeds=None, actives=None):
    n = len(events)
    speeds = speeds if speeds is not None else [0.0] * n
    return Records(
        [
            {
                "episode": e,
                "condition": ABA.at(e).label,
                "growth/event": events[e],
                "growth/active": (actives or [0] * n)[e],
                "learn/speed_cm_s": speeds[e],
                "learn/reward": speeds[e] / 100,
            }
            for e in range(n)
        ]
    )


def test_forgetting_is_the_relative_drop_from_the_best():
    # A learned to 1.0, fell to 0.5 while B was learned, B itself never forgotten
    r = np.array([[1.0, -0.2], [0.5, 0.8], [0.5, 0.8]])
    assert cl.forgetting(r, ABA, [A, B]) == pytest.approx((0.5 + 0.0) / 2)
    # nothing lost, or better: zero or negative
    assert cl.forgetting(np.array([[1.0, 0], [1.0, 1.0], [1.2, 1.0]]), ABA, [A, B]) < 0
    assert cl.average_performance(r) == pytest.approx(0.65)


def test_conditions_never_learned_are_left_out_of_forgetting():
    r = np.array([[-0.1, -0.2], [-0.3, 0.8], [-0.5, 0.4]])
    assert cl.forgetting(r, ABA, [A, B]) == pytest.approx(0.5)


def test_pooled_forgetting_weighs_each_condition_by_what_it_learned():
    # A learned to 1.0 and kept 0.9; B barely learned (0.01) and lost it all
    r = np.array([[1.0, 0.0], [0.9, 0.01], [0.9, 0.0]])
    assert cl.forgetting(r, ABA, [A, B]) == pytest.approx((0.1 + 1.0) / 2)
    assert cl.pooled_forgetting(r, ABA, [A, B]) == pytest.approx(0.11 / 1.01)
    r = np.array([[1.0, -0.2], [0.5, 0.8], [0.5, 0.8]])  # bests alike: near the mean of ratios
    assert cl.pooled_forgetting(r, ABA, [A, B]) == pytest.approx(0.5 / 1.8)


def test_selection_accuracy_counts_steps_on_the_skill_that_learned_it():
    e = evaluations(
        [[1, 0], [1, 1], [1, 1]],
        selected=[[(1.0, 0.0), (1.0, 0.0)], [(1.0, 0.0), (0.25, 0.75)], [(0.5, 0.5), (0.0, 1.0)]],
        owners=[[0, None], [0, 1], [0, 1]],
    )
    assert cl.selection_accuracy(e) == pytest.approx((1 + 1 + 0.75 + 0.5 + 1) / 5)


def test_false_growths_are_growths_on_what_was_learned_already():
    events = ["none"] * 30
    events[3] = "grow"  # on the first condition: it had its skill from the start
    events[10] = "grow"  # B is new: a true growth
    events[12] = "grow"  # B again, already grown for
    events[21] = "grow"  # A, met before
    counts = cl.growth_counts(records(events), ABA)
    assert counts == {"growths": 4, "reuses": 0, "false_growths": 3}


def test_recovery_needs_the_old_speed_back_within_five_episodes_without_growth():
    e = evaluations([[0.2, 0.0], [0.1, 0.2], [0.2, 0.2]])  # A's best progress: 20 cm/s
    speeds = [0.0] * 30
    speeds[23] = 19.0  # 95 % of 20 on the 4th episode back
    assert cl.recovery(records(["none"] * 30, speeds), e, ABA) == 1.0
    speeds[23] = 17.0
    assert cl.recovery(records(["none"] * 30, speeds), e, ABA) == 0.0
    events = ["none"] * 30
    events[20] = "grow"
    speeds[23] = 19.0
    assert cl.recovery(records(events, speeds), e, ABA) == 0.0


def test_forward_transfer_is_zero_for_the_reference_and_one_at_its_final_skill():
    assert cl.forward_transfer(0.3, 0.3, 0.9) == 0.0
    assert cl.forward_transfer(0.9, 0.3, 0.9) == 1.0
    assert np.isnan(cl.forward_transfer(0.3, 0.3, 0.3))


def test_isolated_runs_fill_the_sequence_matrix_in_order():
    schedule = cl.isolated_schedule(ABA, A)
    assert schedule.episodes == 20 and [e for e, _ in schedule.changes] == [0, 10]
    a = Evaluations([A], [10, 20], [[Evaluation(1.0, 1.0)], [Evaluation(2.0, 2.0)]], [[0], [0]])
    b = Evaluations([B], [10], [[Evaluation(5.0, 5.0)]], [[0]])
    m = cl.isolated_matrix(ABA, [A, B], {A: a, B: b}).matrix()
    np.testing.assert_array_equal(m[:, 0], [1.0, 1.0, 2.0])
    assert np.isnan(m[0, 1]) and m[1, 1] == m[2, 1] == 5.0


def test_speed_versions_of_average_performance_and_forgetting_read_the_progress_matrix():
    e = evaluations([[0.2, 0.0], [0.1, 0.3], [0.05, 0.3]])  # progress = 100 × reward
    m = cl.run_metrics(e, None, ABA)
    assert m["average_speed_cm_s"] == pytest.approx(100 * m["average_performance"])
    assert m["forgetting_speed"] == pytest.approx(m["forgetting"])
    assert m["forgetting"] == pytest.approx((0.75 + 0.0) / 2)  # A: 0.2 → 0.05; B kept


def test_the_continual_results_show_every_method_s_matrix_and_the_league_figure(tmp_path):
    from pathlib import Path

    from gollum.experiments.benchmark_results import benchmark_sections

    bench = tmp_path / "benchmarks"
    bench.mkdir()
    repo = Path(__file__).parents[2] / "benchmarks" / "results" / "continual.json"
    (bench / "continual.json").write_text(repo.read_text())
    text = "\n".join(benchmark_sections(bench, tmp_path / "images"))
    for sequence in ("directions", "leg-loss", "slopes", "slopes-dysfunction", "terrains"):
        assert f"images/continual_{sequence}.png" in text
        assert (tmp_path / "images" / f"continual_{sequence}.png").stat().st_size > 10_000
    assert "images/continual_league_reward.png" in text
    assert (
        "| forgetting (speed) | forgetting pooled | forgetting pooled (speed) | forward transfer |"
        in text
    )


def test_the_league_goes_on_from_its_json_without_the_run_directories(tmp_path):
    """benchmarks/continual.py counts a row of its JSON as finished while its
    settings' fingerprint matches: a second invocation on another runs
    folder runs nothing and writes the same rows; a row whose fingerprint
    no longer matches (settings changed) and ``--rerun`` run again."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).parents[2] / "benchmarks" / "continual.py"
    out = tmp_path / "league.json"

    def league(runs, *extra):
        args = ["--seeds", "1", "--workers", "1", "--scale", "0.02", "--experiments", "leg-loss"]
        args += ["--variants", "full", "--runs", str(tmp_path / runs), "--json", str(out)]
        done = subprocess.run(
            [sys.executable, str(script), *args, *extra], capture_output=True, text=True
        )
        assert done.returncode == 0, done.stderr
        return json.loads(out.read_text())["leg-loss"], (tmp_path / runs).exists()

    first, ran = league("a")
    assert ran and {"full", "isolated"} <= set(first)
    assert first["full"]["per_seed"][0]["seed"] == 0
    again, ran = league("b")
    assert not ran and again == first
    stale = json.loads(out.read_text())
    stale["leg-loss"]["full"]["per_seed"][0]["fingerprint"] = "0" * 16
    out.write_text(json.dumps(stale))
    league("c")
    assert (tmp_path / "c" / "leg-loss" / "full").exists()
    assert not (tmp_path / "c" / "leg-loss" / "isolated").exists()
    league("d", "--rerun")
    assert (tmp_path / "d" / "leg-loss" / "isolated").exists()
