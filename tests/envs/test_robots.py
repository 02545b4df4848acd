"""docs/robots.md's "bring your own robot" runs as written, and a run on it resumes."""

import json
import re
from pathlib import Path

import numpy as np
import pytest

from gollum.faults import records_without_times
from gollum.learning import resume, start
from gollum.learning.loop import advance
from gollum.runs import Records

LOCOMOTION = (
    "Ant-v5",
    "HalfCheetah-v5",
    "Hopper-v5",
    "Walker2d-v5",
    "Swimmer-v5",
    "Humanoid-v5",
    "HumanoidStandup-v5",
)
"""Gymnasium's MuJoCo bodies with limbs on a free or sliding root (the rest
of its MuJoCo ids are refused: test_a_body_the_adapter_cannot_drive…)."""

GUIDE = Path(__file__).parents[2] / "docs" / "robots.md"


def test_a_robot_of_thirty_lines_runs_and_resumes_exactly(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    blocks = re.findall(r"```python\n(.*?)```", GUIDE.read_text(), flags=re.S)
    env_code = blocks[0]
    assert len([line for line in env_code.splitlines() if line.strip()]) <= 30
    namespace: dict = {}
    for i, code in enumerate(blocks):
        exec(compile(code, f"{GUIDE.name} block {i + 1}", "exec"), namespace)
    assert namespace["run"].learner.net.output.n_joints == 2
    from gymnasium.utils.env_checker import check_env

    check_env(namespace["Swimmer"](), skip_render_check=True)
    split = start(namespace["config"], tmp_path / "split")
    advance(split, until=1, progress=False)
    split.close()
    resume(tmp_path / "split", progress=False)
    assert records_without_times(tmp_path / "runs/my-swimmer") == records_without_times(
        tmp_path / "split"
    )


def test_the_half_cheetah_learns_from_the_command_line_and_resumes_exactly(tmp_path):
    from gollum.cli import main
    from gollum.envs.conditions import Condition, Schedule
    from gollum.learning import RunConfig
    from gollum.network import load

    run = tmp_path / "cheetah"
    argv = ["learn", "--env", "gollum/HalfCheetah-v0", "--episodes", "4", "--out", str(run)]
    assert main(argv) == 0
    assert load(run / "network.npz").output.n_joints == 6
    config = RunConfig(Schedule.constant(Condition(), 4), seed=0, env_id="gollum/HalfCheetah-v0")
    split = start(config, tmp_path / "split")
    advance(split, until=2, progress=False)
    split.close()
    resume(tmp_path / "split", progress=False)
    assert records_without_times(run) == records_without_times(tmp_path / "split")


def test_video_sim_and_compare_take_any_robot(tmp_path, capsys):
    from gollum.cli import main

    run = tmp_path / "ant"
    assert main(["learn", "--env", "gollum/Ant-v0", "--episodes", "2", "--out", str(run)]) == 0
    assert main(["video", str(run), "--seconds", "0.5", "--activity"]) == 0
    assert (run / "video.mp4").stat().st_size > 0
    net = str(run / "network.npz")
    assert main(["sim", "--env", "gollum/Ant-v0", "--policy", net, "--seconds", "0.5"]) == 0
    assert main(["sim", "--env", "gollum/Ant-v0", "--seconds", "0.5"]) == 2
    assert "gollum/Ant-v0 has no scripted gait" in capsys.readouterr().err
    out = tmp_path / "compare.json"
    argv = ["compare", "--env", "gollum/HalfCheetah-v0", "--methods", "gollum,cpg-rbf"]
    assert main([*argv, "--seeds", "1", "--episodes", "3", "--out", str(out)]) == 0
    import json

    assert set(json.loads(out.read_text())["speed_cm_s"]) == {"gollum", "cpg-rbf"}


def test_every_robot_reports_its_reward_terms_with_its_own_mass():
    import gymnasium as gym

    from gollum.rewards import GRAVITY, reward

    robots = ("MORF", "MORF-amputated", "Ant", "HalfCheetah", "Pusher")
    for env_id in (f"gollum/{r}-v0" for r in robots):
        env = gym.make(env_id).unwrapped
        env.reset(seed=0)
        info = env.step(env.output_spec.offsets + 0.1)[4]
        terms = info["reward_terms"]
        power = float(np.sum(info["power"]))
        standby = getattr(env, "standby_w", 0.0)  # MORF's 18 servos at rest: 8.64 W
        assert standby == (8.64 if env_id.startswith("gollum/MORF") else 0.0)
        cot = env.mass * GRAVITY * terms["progress"]
        assert terms["inverse_cot"] == pytest.approx(cot / (power + standby))
        assert terms["inverse_cot_paper"] == pytest.approx(cot / power)
        assert reward("speed", info) == terms["progress"] == info["velocity"]
        if not env_id.startswith("gollum/MORF"):  # the body's mass, from its model
            assert 0 < env.mass <= float(env.model.body_mass.sum())
    intact = gym.make("gollum/MORF-v0").unwrapped.mass
    assert intact == 4.7  # the paper's
    assert gym.make("gollum/MORF-v0", legs_lost=("LM",)).unwrapped.mass < intact
    assert gym.make("gollum/MORF-amputated-v0").unwrapped.mass < intact


def test_explain_and_interpret_read_the_runs_robot(tmp_path, capsys):
    """A run of the Ant: its behaviour model names the Ant's inputs, and its
    XAI rollouts walk the Ant (a network of 2 inputs would not fit MORF)."""
    import json

    from gollum.cli import main

    run = tmp_path / "ant"
    assert main(["learn", "--env", "gollum/Ant-v0", "--episodes", "2", "--out", str(run)]) == 0
    assert main(["explain", str(run)]) == 0
    model = json.loads((run / "explain" / "behavior_model.json").read_text())
    assert set(model["skills"][0]["template"]) == {"pitch", "roll"}
    capsys.readouterr()
    assert main(["interpret", str(run)]) == 0
    assert "fidelity_r2" in capsys.readouterr().out


@pytest.mark.parametrize("env_id", LOCOMOTION)
def test_every_gymnasium_locomotion_body_learns_by_its_own_id_and_resumes_exactly(env_id, tmp_path):
    """``--env Walker2d-v5`` as typed: the generic adapter drives the body
    from its model (joints, ranges, posture, PD gains, heading, falls), a
    run learns a few episodes and a resumed run gives the same records."""
    from gollum.envs.conditions import Condition, Schedule
    from gollum.learning import RunConfig

    config = RunConfig(
        Schedule.constant(Condition(), 4), seed=1, env_id=env_id, evaluation_steps=20
    )
    whole = tmp_path / "whole"
    run = start(config, whole)
    advance(run, progress=False)
    run.close()
    part = start(config, tmp_path / "part")
    advance(part, until=2, progress=False)
    part.close()
    resume(tmp_path / "part", progress=False)
    assert records_without_times(whole) == records_without_times(tmp_path / "part")
    speeds = Records.load(whole).column("learn/speed_cm_s")
    assert len(speeds) == 4 and np.isfinite(speeds).all()
    body = json.loads((whole / "config.json").read_text())["body"]
    n = run.learner.net.output.n_joints
    assert len(body["joints"]) == len(body["pd_per_rad"]) == len(body["posture_rad"]) == n
    unhealthy = env_id in ("Swimmer-v5", "HalfCheetah-v5", "HumanoidStandup-v5")  # no health test
    assert body["fall"] == ("upright cos >= 0" if unhealthy else "is_healthy")


def pd_laws(env):
    """Each driven joint's actuator, inertia at qpos0, gear, and the PD gains
    the adapter recorded (command per rad, per rad/s)."""
    m, spec, body = env.model, env.output_spec, env.derived
    actuators = [i for i in range(m.nu) if m.joint(int(m.actuator_trnid[i, 0])).name in spec.names]
    dofs = [m.joint(name).dofadr[0] for name in spec.names]
    kp, kd = np.array(body["pd_per_rad"]), np.array(body["pd_per_rad_s"])
    return actuators, m.dof_M0[dofs], m.actuator_gear[actuators, 0], kp, kd


@pytest.mark.parametrize("env_id", LOCOMOTION)
def test_the_derived_pd_law_follows_a_gait_and_answers_a_quarter_range_error_in_full(env_id):
    """The generic adapter's stiffness: a joint off its target by a quarter
    of its range gets the actuator's whole command (it holds a load), and no
    joint is softer than a 3 Hz oscillator on its own inertia (it follows a
    gait); damping is critical."""
    from gollum.envs import make_env

    env = make_env(env_id)
    spec, (actuators, inertia, gear, kp, kd) = env.output_spec, pd_laws(env)
    half = np.diff(env.model.actuator_ctrlrange[actuators], axis=1)[:, 0] / 2
    assert (kp * (spec.upper - spec.lower) / 4 >= half * (1 - 1e-9)).all()
    assert (kp * gear >= inertia * (2 * np.pi * 3) ** 2 * (1 - 1e-9)).all()
    np.testing.assert_allclose(kd * gear, 2 * np.sqrt(kp * gear * inertia))
    env.close()


def test_a_cheetah_on_its_back_falls_and_an_ant_that_leaves_the_area_is_carried_back():
    """HalfCheetah-v5 has no health test: upside down is a fall, set back on
    its feet; gollum/Ant-v0 keeps MORF's test area: past its front edge it is
    carried back to the start."""
    import mujoco

    from gollum.envs import make_env

    cheetah = make_env("HalfCheetah-v5")
    cheetah.reset(seed=0)
    cheetah.data.qpos[2] = np.pi  # rooty: on its back
    mujoco.mj_forward(cheetah.model, cheetah.data)
    *_, info = cheetah.step(cheetah.output_spec.offsets)
    assert info["fell"] and cheetah.data.xmat[1, 8] > 0.9
    ant = make_env("gollum/Ant-v0")
    ant.reset(seed=0)
    *_, info = ant.step(ant.output_spec.offsets)
    assert not info["carried_back"]
    ant.data.qpos[0] = 1.6  # past the area's front edge (1.5 m ahead)
    mujoco.mj_forward(ant.model, ant.data)
    *_, info = ant.step(ant.output_spec.offsets)
    assert info["carried_back"] and abs(ant.data.qpos[0]) < 0.05
    assert ant.derived["area_m"] == [-0.4, 1.5, 0.45]


@pytest.mark.parametrize(
    "env_id, reason",
    [
        ("Reacher-v5", "fixed base"),
        ("Pusher-v5", "fixed base"),
        ("InvertedPendulum-v5", "no actuator drives a hinge joint of a limb"),
        ("InvertedDoublePendulum-v5", "no actuator drives a hinge joint of a limb"),
        ("CartPole-v1", "not a MuJoCo body"),
    ],
)
def test_a_body_the_adapter_cannot_drive_is_refused_saying_why(env_id, reason, tmp_path, capsys):
    from gollum.cli import main

    out = tmp_path / "run"
    assert main(["learn", "--env", env_id, "--episodes", "2", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert reason in err and "\n" not in err, err
    assert not out.exists()


@pytest.mark.parametrize("env_id", ["Ant-v5", "HalfCheetah-v5", "Walker2d-v5"])
def test_the_adapter_bounds_the_gait_where_its_slowest_pd_law_follows_80_percent(env_id):
    """The generic adapter's shortest gait cycle is where the slowest
    joint's PD law (on its own inertia, undisturbed) still follows 80 % of
    a sine's swing."""
    from scipy.integrate import solve_ivp

    from gollum.envs import make_env

    env = make_env(env_id)
    body, (_, inertia, gear, kp, kd) = env.derived, pd_laws(env)
    slowest = int(np.argmin(kp * gear / inertia))
    omega = 2 * np.pi / (body["shortest_cycle_steps"] * env.dt)

    def joint(t, x):
        error = np.sin(omega * t) - x[0]
        return [x[1], gear[slowest] * (kp[slowest] * error - kd[slowest] * x[1]) / inertia[slowest]]

    period = 2 * np.pi / omega
    t = np.linspace(10 * period, 12 * period, 400)
    q = solve_ivp(joint, (0, t[-1]), [0.0, 0.0], t_eval=t, rtol=1e-9, atol=1e-12).y[0]
    assert (q.max() - q.min()) / 2 == pytest.approx(0.8, abs=0.01)
    env.close()


def test_an_arm_on_a_fixed_base_is_the_adapter_with_a_task():
    """gollum/Pusher-v0 goes through the generic adapter with a task: its
    reset keeps the object and goal where the seed placed them, its
    progress is the object's approach to the goal per second, its
    feedback the fingertip's offset from the object, and it never falls."""
    import mujoco

    from gollum.envs import make_env
    from gollum.envs.pusher import object_to_goal

    env = make_env("gollum/Pusher-v0")
    places = []
    for seed in (0, 1):
        obs, _ = env.reset(seed=seed)
        places.append(env.data.body("object").xpos[:2].copy())
        np.testing.assert_allclose(env.data.qpos[:7], env.output_spec.offsets)
    assert not np.allclose(*places), "the seed places the object"
    m, d = env.model, env.data
    tip, held = d.body("tips_arm").xpos, d.body("object").xpos
    d.qpos[m.joint("obj_slidex").qposadr[0]] += tip[0] - held[0] + 0.03  # just ahead of the tip
    d.qpos[m.joint("obj_slidey").qposadr[0]] += tip[1] - held[1]
    mujoco.mj_forward(m, d)
    moved = []
    for t in range(40):  # lift the shoulder and open the elbow: the tip sweeps into the object
        q = env.output_spec.offsets.copy()
        q[1], q[3] = 0.02 * t, min(0.0, -1.0 + 0.03 * t)
        before = object_to_goal(d)
        obs, r, *_, info = env.step(q)
        assert r == info["velocity"] == pytest.approx((before - object_to_goal(d)) / 0.05)
        np.testing.assert_allclose(obs, d.body("tips_arm").xpos - d.body("object").xpos)
        assert not info["fell"] and info["joint_position"].shape == (7,)
        moved.append(abs(r) > 1e-3)
    assert any(moved), "the arm pushed the object"
    assert env.derived["fall"].startswith("none: a fixed base")
    env.close()
