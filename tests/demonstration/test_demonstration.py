"""Programming by demonstration: files, recorder, fit, growth rule, CLI."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest

import gollum.envs  # noqa: F401 - registers the robots
from gollum.cli import main
from gollum.demonstration import (
    Cycle,
    Demonstration,
    DemonstrationFileError,
    ImitationConfig,
    Motion,
    imitate,
    load,
    record,
    save,
)
from gollum.demonstration.motions import MORF_WAVE, WALK
from gollum.demonstration.period import demo_period, match_tau
from gollum.network import GollumNetwork, NetworkConfig, OutputSpec, fit_selection
from gollum.network.timing import ring_period

SPEC = OutputSpec.uniform(3, gain=1.0, limit=1.5)


def teacher_network(tau: float, skills: int, seed: int = 0) -> GollumNetwork:
    """A known network: ``skills`` rings with random motor weights, each
    selected by its own one-hot context."""
    rng = np.random.default_rng(seed)
    net = GollumNetwork(skills, SPEC, NetworkConfig(tau=tau))
    for _ in range(skills - 1):
        net.grow(0)
    net.params.W_M[:] = rng.uniform(-0.5, 0.5, net.params.W_M.shape)
    for k in range(skills):
        net.params.W_O[net.structure.neurons(k)] = np.eye(skills)[k]
    fit_selection(net.params, net.structure)
    return net


def demonstrate(net: GollumNetwork, order: list[int], cycles: int, period: int) -> Demonstration:
    """The known network's joint targets for ``cycles`` periods of each skill
    in ``order``, cued one quarter period ahead as the fit expects."""
    k = net.n_subnetworks
    cue = np.repeat(np.eye(k)[order], cycles * period, axis=0)
    early = np.concatenate([cue[period // 4 :], np.repeat(cue[-1:], period // 4, axis=0)])
    net.reset(early[0])
    q = np.array([net.step(c) for c in early])
    time = np.arange(len(q)) * 0.05
    return Demonstration(time, q, SPEC.names, cue, tuple(f"cue{i}" for i in range(k)))


def test_a_demonstration_made_by_a_known_network_is_recovered():
    tau = match_tau(20, 2)
    net = teacher_network(tau, 2)
    demo = demonstrate(net, [0, 1, 0], cycles=4, period=20)
    fit = imitate(demo, SPEC)
    assert fit.network.n_subnetworks == 2
    assert [s["skill"] for s in fit.segments] == [0, 1, 0]
    assert max(s["rms_rad"] for s in fit.segments) < 0.01
    assert abs(fit.period_steps - 20) < 0.2


def test_a_repeated_part_is_reused_and_a_new_one_grows():
    tau = match_tau(20, 2)
    net = teacher_network(tau, 3, seed=1)
    demo = demonstrate(net, [0, 1, 0, 2, 1], cycles=3, period=20)
    fit = imitate(demo, SPEC)
    assert fit.network.n_subnetworks == 3
    skills = [s["skill"] for s in fit.segments]
    assert skills[0] == skills[2] and skills[1] == skills[4]
    assert len(set(skills)) == 3
    # the value V and bound V_delta of each skill hold its fitting error
    w_v, w_vd = fit.network.params.W_V[::4], fit.network.params.W_Vd[::4]
    assert (w_vd >= ImitationConfig().tolerance).all() and (w_v < w_vd).all()


def test_one_odd_cycle_does_not_grow_a_skill():
    tau = match_tau(20, 2)
    net = teacher_network(tau, 1)
    demo = demonstrate(net, [0], cycles=6, period=20)
    q = demo.q.copy()
    q[62:78] += 0.6  # one cycle disturbed (a bump), as a transient would be
    bumped = Demonstration(demo.time, q, demo.joint_names, demo.context, demo.context_names)
    assert imitate(bumped, SPEC).network.n_subnetworks == 1
    impatient = imitate(bumped, SPEC, config=ImitationConfig(patience=1))
    assert impatient.network.n_subnetworks == 2


def test_without_context_the_parts_are_told_apart_by_their_error():
    tau = match_tau(20, 2)
    net = teacher_network(tau, 2, seed=2)
    demo = demonstrate(net, [0, 1, 0], cycles=4, period=20)
    bare = Demonstration(demo.time, demo.q, demo.joint_names)
    fit = imitate(bare, SPEC)
    assert fit.network.n_subnetworks == 2
    assert fit.context_names == ("skill 0", "skill 1")
    assert max(s["rms_rad"] for s in fit.segments) < 0.05


@pytest.mark.parametrize("period", [16.0, 20.0, 33.0])
def test_tau_is_matched_to_the_period(period):
    tau = match_tau(period, 2)
    assert abs(ring_period(tau, 2, cycles=20) - period) < 0.6


def test_the_period_of_a_periodic_motion_is_found():
    t = np.arange(300)
    q = np.column_stack([np.sin(2 * np.pi * t / 23.5), np.cos(2 * np.pi * t / 23.5) ** 3])
    assert demo_period(q) == pytest.approx(23.5, abs=0.1)
    with pytest.raises(ValueError, match="no periodic motion"):
        demo_period(np.column_stack([t, t]).astype(float))


@pytest.mark.parametrize("suffix", [".csv", ".npz"])
def test_files_round_trip(tmp_path, suffix):
    demo = Demonstration(
        np.array([0.0, 0.05, 0.1]),
        np.array([[0.1, 0.2], [0.3, 0.4], [0.5, 0.6]]),
        ("a", "b"),
        np.array([[1.0], [0.0], [0.0]]),
        ("cue",),
        ("x", "y", "y"),
        "gollum/MORF-v0",
    )
    back = load(save(demo, tmp_path / f"d{suffix}"))
    assert back.joint_names == demo.joint_names and back.context_names == ("cue",)
    np.testing.assert_array_equal(back.q, demo.q)
    np.testing.assert_array_equal(back.context, demo.context)
    assert back.segment == demo.segment and back.env_id == "gollum/MORF-v0"
    assert [s[0] for s in back.spans()] == ["x", "y"]


def test_bad_files_and_bad_demonstrations_say_what_is_wrong(tmp_path):
    with pytest.raises(DemonstrationFileError, match="no such"):
        load(tmp_path / "missing.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("time,a\n0.0,1.0\n0.1,oops\n0.2,1.0\n")
    with pytest.raises(DemonstrationFileError, match="invalid demonstration"):
        load(bad)
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(DemonstrationFileError, match="unreadable"):
        load(tmp_path / "junk.npz")
    with pytest.raises(ValueError, match="strictly increasing"):
        Demonstration(np.array([0.0, 0.0]), np.zeros((2, 1)), ("a",))
    with pytest.raises(ValueError, match="not the robot's"):
        imitate(Demonstration(np.arange(40.0), np.zeros((40, 1)), ("a",)), SPEC)


def test_resampling_keeps_the_motion_and_holds_the_context():
    t = np.linspace(0, 1, 11)
    demo = Demonstration(t, t[:, None] * 2, ("a",), (t[:, None] > 0.5) * 1.0, ("late",))
    at = demo.at_rate(20)
    assert at.n_samples == 21
    np.testing.assert_allclose(at.q[:, 0], 2 * at.time)
    assert at.context[10, 0] == 0.0 and at.context[12, 0] == 1.0


def test_times_in_milliseconds_are_refused_before_anything_is_allocated(tmp_path, capsys):
    t = np.arange(0.0, 49_000.0, 10.0)  # a 49 s recording stamped in ms
    demo = Demonstration(t, np.sin(t / 1000)[:, None], ("LF_TC",), env_id="gollum/MORF-v0")
    with pytest.raises(ValueError, match=r"48990 s at 20 Hz .*\(were they in milliseconds\?\)"):
        demo.at_rate(20)
    save(demo, tmp_path / "ms.csv")
    assert main(["imitate", str(tmp_path / "ms.csv"), "--out", str(tmp_path / "run")]) == 2
    assert "were they in milliseconds?" in capsys.readouterr().err
    with pytest.raises(ValueError, match="positive and finite"):
        demo.at_rate(float("nan"))


def test_the_recorder_samples_the_robot_moved_by_a_script():
    env = gym.make("gollum/MORF-v0").unwrapped
    motion = Motion("gollum/MORF-v0", 1.0, ((WALK, 2), (MORF_WAVE, 1)))
    demo = record(env, motion)
    assert demo.q.shape == (60, 18) and demo.context_names == ("walk", "wave")
    assert demo.segment[0] == "walk" and demo.segment[-1] == "wave"
    assert demo.env_id == "gollum/MORF-v0"
    rf_cf = demo.joint_names.index("RF_CF")
    assert demo.q[45:, rf_cf].mean() > demo.q[:40, rf_cf].mean() + 0.3  # the leg is up
    again = record(env, demo)  # a demonstration replayed as targets
    assert again.q.shape == demo.q.shape and again.segment == demo.segment


def test_a_cycle_visits_its_key_poses():
    spec = OutputSpec.uniform(1)
    cycle = Cycle("c", ({"j0": 0.0}, {"j0": 0.4}, {"j0": 0.0}, {"j0": -0.4}))
    assert cycle(0.25, spec)[0] == pytest.approx(0.4)
    assert cycle(0.25 + 0.06, spec, dwell=0.3)[0] == pytest.approx(0.4)  # held
    assert 0.0 < cycle(0.125, spec)[0] < 0.4


def test_imitate_and_explain_from_the_command_line(tmp_path, capsys):
    env = gym.make("gollum/Pusher-v0").unwrapped
    from gollum.demonstration.motions import PUSH, SWEEP

    demo = record(env, Motion("gollum/Pusher-v0", 3.0, ((PUSH, 2), (SWEEP, 3))))
    path = save(demo, tmp_path / "arm.csv")
    run = tmp_path / "run"
    assert main(["imitate", str(path), "--out", str(run)]) == 0
    info = json.loads((run / "imitation.json").read_text())
    assert info["subnetworks"] == 2 and [s["skill"] for s in info["segments"]] == [0, 1]
    assert max(s["rms_rad"] for s in info["segments"]) <= 0.05
    for name in ("network.npz", "replay.npz", "fit.png", "video.mp4"):
        assert (run / name).stat().st_size > 0
    assert main(["explain", str(run)]) == 0
    model = json.loads((run / "explain" / "behavior_model.json").read_text())
    assert [s["segment"] for s in model["sequence"]] == ["push", "sweep"]
    assert "ctx:" not in json.dumps(model) and "push" in json.dumps(model["skills"])
    out = capsys.readouterr().out
    assert "2 subnetwork(s)" in out


def test_demo_record_from_the_command_line(tmp_path, capsys):
    out = tmp_path / "d.npz"
    assert main(["demo-record", "--motion", "nonsense", "--out", str(out)]) == 2
    assert "--motion must be one of" in capsys.readouterr().err
    assert main(["imitate", str(tmp_path / "none.csv"), "--out", str(tmp_path / "r")]) == 2
    assert "no such demonstration file" in capsys.readouterr().err
