"""gollum/MORF-v0: API, conditions, physics properties (issue: MuJoCo MORF)."""

from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import gollum.envs  # noqa: F401 - registers the env
from gollum.envs.arena.terrains import TERRAINS
from gollum.envs.conditions import Condition, Schedule
from gollum.envs.morf import constants as K
from gollum.envs.morf.env import OBSERVATION_NAMES, MorfEnv
from gollum.envs.morf.gaits import Tripod
from gollum.envs.morf.servo import SERVOS


def walk(env: MorfEnv, seconds: float, gait=None) -> tuple[float, list[dict]]:
    """Run ``gait`` (default: tripod); return forward progress (m) and infos."""
    gait = gait or Tripod()
    dist, infos = 0.0, []
    for i in range(int(seconds * 20)):
        _, r, _, _, info = env.step(gait(i * env.dt))
        dist += r * env.dt
        infos.append(info)
    return dist, infos


def fresh(**kwargs) -> MorfEnv:
    env = MorfEnv(**kwargs)
    env.reset(seed=0)
    return env


def test_gymnasium_api():
    env = gym.make("gollum/MORF-v0")
    check_env(env.unwrapped, skip_render_check=True)
    obs, _ = env.reset(seed=1)
    assert obs.shape == (21,) and env.action_space.shape == (18,)
    assert env.unwrapped.observation_structure["hue_std"] == 20
    assert OBSERVATION_NAMES[1] == "LF_TC_dysfunction"


def test_render_smoke():
    env = MorfEnv(render_mode="rgb_array", width=160, height=120)
    env.reset(seed=0)
    env.step(K.standing_pose())
    img = env.render()
    assert img.shape == (120, 160, 3) and img.std() > 5
    env.set_condition(Condition("gravel"))
    assert env.render().shape == (120, 160, 3)
    env.close()


def test_each_ground_has_its_terrains_friction_cone():
    """Gravel's many contacts use pyramidal cones, every other ground the
    model's elliptic ones, also after a change of ground without a reset."""
    import mujoco

    env = fresh(terrain="gravel")
    assert env.model.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL
    for name in ("flat", "rough_paver", "gravel", "thick_sponge"):
        env.set_condition(Condition(name))
        want = "mjCONE_PYRAMIDAL" if TERRAINS[name].cone == "pyramidal" else "mjCONE_ELLIPTIC"
        assert env.model.opt.cone == getattr(mujoco.mjtCone, want)
    assert TERRAINS["gravel"].cone == "pyramidal"
    assert {t.cone for n, t in TERRAINS.items() if n != "gravel"} == {"elliptic"}


@pytest.mark.parametrize("terrain", sorted(TERRAINS))
def test_stands_ten_seconds_on_every_terrain(terrain):
    env = fresh(terrain=terrain)
    start = env.data.body("trunk").xpos.copy()
    _, infos = walk(env, 10.0, gait=lambda t: K.standing_pose())
    end = env.data.body("trunk").xpos
    assert np.all(np.isfinite(env.data.qpos))
    assert not any(i["fell"] or i["carried_back"] for i in infos)
    assert np.linalg.norm(end - start) < 0.02
    assert env._ground_pose()[2] > 0.05, "did not sink through the ground"


def test_tripod_walks_and_conditions_slow_it():
    flat, _ = walk(fresh(), 10.0)
    assert flat / 10.0 >= 0.05, f"flat tripod speed {flat / 10:.3f} m/s below 5 cm/s"
    sponge, _ = walk(fresh(terrain="thick_sponge"), 10.0)
    slope15, _ = walk(fresh(slope_deg=15), 10.0)
    assert sponge < 0.9 * flat
    assert slope15 < 0.97 * flat
    # 25°: at the limit of the robot (see docs/environment.md): it slips and
    # yaws off its heading, and makes well under the flat progress
    env = fresh(slope_deg=25)
    slope25, infos = walk(env, 10.0)
    assert slope25 < 0.65 * flat
    headings = [abs(i["ground_pose"][2]) for i in infos]
    assert max(headings) > 0.3


def test_frozen_joint_holds_under_any_command():
    env = fresh()
    walk(env, 1.0)
    env.set_condition(Condition(frozen=("RF2",)))
    joint = env.data.joint("RF_CF")
    q = float(joint.qpos[0])
    rng = np.random.default_rng(0)
    for _ in range(60):
        obs, *_ = env.step(rng.uniform(env.action_space.low, env.action_space.high))
        assert abs(joint.qpos[0] - q) < 0.01
    assert obs[1 + K.JOINTS.index("RF_CF")] == 1.0 and obs[1:19].sum() == 1.0
    env.set_condition(Condition())
    target = K.standing_pose()
    target[K.JOINTS.index("RF_CF")] = q + 0.3
    for _ in range(20):
        obs, *_ = env.step(target)
    assert obs[1:19].sum() == 0.0
    assert joint.qpos[0] - q > 0.2, "repair frees the joint"


@pytest.mark.parametrize("slope", [0.0, 10.0, 15.0, 25.0])
def test_pitch_sensor_reads_the_slope(slope):
    env = fresh(slope_deg=slope)
    walk(env, 1.0, gait=lambda t: K.standing_pose())
    obs, *_ = env.step(K.standing_pose())
    assert abs(np.rad2deg(obs[0]) - slope) < 1.0


def test_hue_features_separate_the_six_terrains():
    env = fresh()
    ranges = {}
    for name in TERRAINS:
        env.set_condition(Condition(name))
        hues = np.array([env.step(Tripod()(i * env.dt))[0][19:21] for i in range(40)])
        ranges[name] = (hues.min(axis=0), hues.max(axis=0))
    names = sorted(ranges)
    for a in names:
        for b in names:
            if a < b:
                lo_a, hi_a = ranges[a]
                lo_b, hi_b = ranges[b]
                disjoint = (hi_a < lo_b) | (hi_b < lo_a)
                assert disjoint.any(), f"{a} and {b} overlap in both hue features"


def test_same_seed_same_trajectory():
    runs = []
    for _ in range(2):
        env = fresh(terrain="gravel")
        walk(env, 2.0)
        runs.append(env.data.qpos.copy())
    np.testing.assert_array_equal(*runs)


def test_reward_terms_and_info_are_complete():
    env = fresh()
    _, infos = walk(env, 1.0)
    for info in infos:
        terms = info["reward_terms"]
        assert info["velocity"] == terms["progress"]
        cot = 4.7 * 9.81 * terms["progress"] / (info["power"].sum() + 18 * 12 * 0.040)
        assert terms["inverse_cot"] == pytest.approx(cot)
        paper = 4.7 * 9.81 * terms["progress"] / info["power"].sum()
        assert terms["inverse_cot_paper"] == pytest.approx(paper)
        assert info["power"].shape == (18,) and np.all(info["power"] >= 0)
        for key in ("pose", "ground_pose", "joint_torque", "joint_velocity", "terrain", "frozen"):
            assert key in info
    assert np.mean([i["power"].sum() for i in infos]) > 1.0


def test_confined_area_carries_the_robot_back():
    env = fresh()
    env._place(1.45, 0.0, 0.0)
    _, infos = walk(env, 3.0)
    assert any(i["carried_back"] for i in infos)
    assert env._ground_pose()[0] < 1.0


def test_fallen_robot_is_set_upright():
    env = fresh()
    env.data.qpos[3:7] = [0.0, 1.0, 0.0, 0.0]  # upside down
    env.data.qpos[2] = 0.3
    _, infos = walk(env, 1.0, gait=lambda t: K.standing_pose())
    assert infos[0]["fell"] or any(i["fell"] for i in infos)
    assert env.data.xmat[env._trunk, 8] > 0.9


@pytest.mark.parametrize("terrain", ["rough_paver", "gravel"])
def test_a_foot_sunk_into_the_stones_is_set_back_on_them(terrain):
    """MuJoCo's height-field contacts can pull a foot through the field's
    top and hold it there: the env sets the robot back on the stones and
    reports it (``sunk``); a walking tripod never sinks, and the gravel's
    loose layer is meant to be sunk into."""
    env = fresh(terrain=terrain)
    _, infos = walk(env, 2.0)
    assert not any(i["sunk"] for i in infos)
    env.data.qpos[2] -= 0.03  # the trunk, and the feet with it, 3 cm into the ground
    _, infos = walk(env, 1.0, gait=lambda t: K.standing_pose())
    assert infos[0]["sunk"] == (terrain == "rough_paver")
    assert not any(i["sunk"] for i in infos[1:])
    if terrain == "rough_paver":
        assert infos[-1]["pose"][2] > 0.05  # standing on the stones


def test_a_lost_legs_foot_passes_through_the_stones_without_sinking():
    """A lost leg touches nothing: its foot may pass through the ground."""
    env = fresh(terrain="rough_paver", legs_lost=("LM", "RM"))
    lower, _ = K.joint_limits()
    reach = K.standing_pose()
    down = [K.JOINTS.index(f"{leg}_{j}") for leg in ("LM", "RM") for j in ("CF", "FT")]
    reach[down] = lower[down]  # the lost legs stretched down, through the stones
    _, infos = walk(env, 2.0, gait=lambda t: reach)
    assert min(i["pose"][2] for i in infos) > 0.05  # the body stands on four legs
    assert not any(i["sunk"] for i in infos)


def test_condition_change_keeps_joint_state():
    env = fresh()
    walk(env, 0.5)
    q = env.data.qpos[env._qadr].copy()
    env.set_condition(Condition("rough_paver", slope_deg=10))
    np.testing.assert_array_equal(env.data.qpos[env._qadr], q)
    assert env.condition.terrain == "rough_paver"


def test_bad_conditions_are_clear_errors():
    with pytest.raises(ValueError, match="unknown joint 'XX9'"):
        MorfEnv(frozen=("XX9",))
    with pytest.raises(ValueError, match="unknown joint"):
        fresh().set_condition(Condition(frozen=("LF_XX",)))
    assert MorfEnv(frozen=("RF2",)).condition.frozen == ("RF_CF",)  # the paper's name
    with pytest.raises(ValueError, match="terrain 'lava' unknown"):
        Condition("lava")
    with pytest.raises(ValueError, match="slope_deg"):
        Condition(slope_deg=80)


def test_checked_in_model_matches_the_builder():
    from gollum.envs.morf.env import MODEL_PATH
    from gollum.envs.morf.model import build_xml

    assert MODEL_PATH.read_text() == build_xml(), "run `python -m gollum.envs.morf`"


def test_model_mass_and_joints():
    env = fresh()
    m = env.model
    trunk = m.body("trunk").id
    assert m.body_subtreemass[trunk] == pytest.approx(4.7, abs=0.01)
    servos = [m.actuator(j).id for j in K.JOINTS]
    dampers = [m.actuator(f"{leg}_drag_{a}").id for leg in K.LEGS for a in "xyz"]
    assert sorted(servos + dampers) == list(range(m.nu))
    lo, hi = K.joint_limits()
    np.testing.assert_allclose(m.actuator_ctrlrange[servos], np.stack([lo, hi], axis=1), atol=1e-5)
    np.testing.assert_array_equal(env.action_space.low, np.float32(m.actuator_ctrlrange[servos, 0]))


def _dampers(env: MorfEnv) -> np.ndarray:
    return np.array([[env.model.actuator(f"{leg}_drag_{a}").id for a in "xyz"] for leg in K.LEGS])


@pytest.mark.parametrize("terrain", ["thin_mat", "thick_sponge", "gravel"])
def test_deformable_layers_resist_only_the_feet_inside_them(terrain):
    """Resistive force theory: a foot inside the layer meets a force that
    opposes its motion and grows with its depth, at most k · depth; a foot
    above the layer meets none."""
    env = fresh(terrain=terrain)
    layer = TERRAINS[terrain]
    dampers, gait, inside, outside = _dampers(env), Tripod(), 0, 0
    for i in range(60):
        env.step(gait(i * env.dt))
        d = env.data
        force = d.actuator_force[dampers]  # along the ground's axes
        velocity = d.actuator_velocity[dampers]
        depth = layer.layer_top + K.TIP_RADIUS - d.actuator_length[dampers[:, 2]]
        for f, v, h in zip(force, velocity, depth, strict=True):
            if h <= 0:
                outside += 1
                assert not f.any()
            else:
                inside += 1
                assert f @ v <= 1e-12
                assert np.linalg.norm(f) <= layer.resistance * h * (1 + 1e-9)
    assert inside
    assert outside or terrain == "thick_sponge"  # the tripod never clears 4 cm of foam


def test_dampers_stay_off_on_rigid_ground():
    env = fresh(terrain="rough_paver", slope_deg=10)
    walk(env, 1.0)
    assert not env.data.actuator_force[_dampers(env)].any()


def test_the_sponge_slows_walking_because_it_resists(monkeypatch):
    """Without the layer's resistance the feet only sink (MuJoCo's soft
    contact) and the tripod gait keeps most of its speed."""
    from dataclasses import replace

    from gollum.envs.arena import terrains

    resisting, _ = walk(fresh(terrain="thick_sponge"), 5.0)
    sponge = replace(TERRAINS["thick_sponge"], resistance=0.0)
    monkeypatch.setitem(terrains.TERRAINS, "thick_sponge", sponge)
    sinking, _ = walk(fresh(terrain="thick_sponge"), 5.0)
    assert resisting < 0.8 * sinking


def test_a_restored_state_repeats_the_walk_on_the_sponge_bit_for_bit():
    env = fresh(terrain="thick_sponge")
    walk(env, 1.0)
    state = env.get_state()
    walk(env, 1.0)
    other = fresh()
    other.set_state_from(state)
    walk(other, 1.0)
    np.testing.assert_array_equal(env.data.qpos, other.data.qpos)


def test_turning_round_is_carried_back_facing_up():
    env = fresh(slope_deg=10)
    env._place(0.3, 0.0, 2.0)  # facing downhill-ish
    _, infos = walk(env, 0.2, gait=lambda t: K.standing_pose())
    assert infos[0]["carried_back"]
    assert abs(env._ground_pose()[3]) < 0.1


def test_calibrated_conditions_stop_the_flat_gait_where_the_robot_stopped(tmp_path):
    """The gait learned on the flat floor (200 episodes, inverse-CoT reward,
    seed 0), frozen: it slides back down 25° (the paper: "beyond the robot
    capability"), still climbs 15°, keeps its reward on the rough paver
    ("the same gait works"), loses more of it on loose gravel and nearly all
    of it in the thick sponge (its feet stuck) and on the thin mat. The
    learner is the one the conditions were calibrated with (the paper's
    motor layer, benchmarks/conditions.py)."""
    from gollum.learning.config import PAPER_MOTOR, LearnerConfig
    from gollum.learning.evaluate import frozen
    from gollum.learning.loop import RunConfig, learn

    learner = LearnerConfig.from_dict({"reward": "cot", **PAPER_MOTOR})
    config = RunConfig(Schedule.constant(Condition(), 200), learner, seed=0)
    net = learn(config, tmp_path, progress=False).learner.net
    flat = frozen(net, Condition(), "cot", steps=200)

    def ratio(c):
        return frozen(net, c, "cot", steps=200).reward / flat.reward

    assert frozen(net, Condition(slope_deg=25), "cot", steps=200).speed_cm_s < 0
    assert ratio(Condition(slope_deg=15)) > 0.2
    paver = ratio(Condition("rough_paver"))
    assert ratio(Condition("gravel")) < paver - 0.1 and paver > 0.7
    assert ratio(Condition("thick_sponge")) < 0.25 and ratio(Condition("thin_mat")) < 0.35


def fresh_python(code: str) -> str:
    """What a fresh interpreter running ``code`` prints (stripped); its
    stderr in the failure if it fails."""
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip()


def test_import_gollum_registers_the_env_gymnasium_style():
    """A fresh interpreter: ``import gollum`` alone is enough for gym.make."""
    for imports in ("import gymnasium as gym, gollum", "import gollum; import gymnasium as gym"):
        code = f"{imports}; gym.register_envs(gollum); print(gym.make('gollum/MORF-v0').spec.id)"
        assert fresh_python(code) == "gollum/MORF-v0", imports


def test_threads_reaching_their_first_env_together_all_get_it():
    """Gymnasium is imported on first use; a sweep's threads reach their
    first env (or read a run's env id) at the same moment, and each gets
    it, registered (a fresh interpreter, eight threads)."""
    code = (
        "import threading\n"
        "from gollum.envs import make_env, registered_id\n"
        "errors = []\n"
        "def first(i):\n"
        "    try:\n"
        "        registered_id('gollum/MORF-v0', 'x') if i % 2 else make_env('gollum/MORF-v0')\n"
        "    except Exception as e:\n"
        "        errors.append(repr(e))\n"
        "threads = [threading.Thread(target=first, args=(i,)) for i in range(8)]\n"
        "[t.start() for t in threads]\n"
        "[t.join() for t in threads]\n"
        "print(errors)"
    )
    assert fresh_python(code) == "[]"


def test_the_command_starts_without_the_heavy_libraries():
    """``gollum --version`` and the parser import neither Gymnasium (whose
    import registers the envs once it happens), SciPy, Matplotlib nor
    torch: each is imported where it is used, so the command starts fast."""
    code = (
        "import sys, contextlib, io, gollum.cli\n"
        "with contextlib.suppress(SystemExit), contextlib.redirect_stdout(io.StringIO()):\n"
        "    gollum.cli.main(['--version'])\n"
        "gollum.cli.build_parser()\n"
        "print(sorted({m.split('.')[0] for m in sys.modules} & "
        "{'gymnasium', 'scipy', 'matplotlib', 'torch', 'mujoco'}))"
    )
    assert fresh_python(code) == "[]"


def test_a_scaled_schedule_keeps_every_condition_in_order():
    from gollum.envs.conditions import PRESETS

    full = PRESETS["terrains"]
    short = full.scaled(0.02)
    assert [c for _, c in short.changes] == [c for _, c in full.changes]
    assert short.episodes < 30 and all(short.at(e) == c for e, c in short.changes)
    with pytest.raises(ValueError, match="positive"):
        full.scaled(0)


def test_normalised_actions_and_joint_states_pass_check_env_without_warnings():
    import warnings

    env = MorfEnv(joint_states=True, normalized_actions=True)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=True)
    assert [str(w.message) for w in caught] == []
    obs, _ = env.reset(seed=0)
    assert obs.shape == (57,) and env.observation_structure["RH_FT_velocity"] == 56
    obs, *_ = env.step(np.zeros(18, dtype=np.float32))  # zero offset: the standing posture
    servos = [env.model.actuator(j).id for j in K.JOINTS]
    np.testing.assert_allclose(env.data.ctrl[servos], K.standing_pose())
    assert gym.make("gollum/MORF-v0").spec.max_episode_steps == 400


def test_servo_profiles_datasheet_and_the_papers_simulator():
    """paper-sim: at most 4.8 N·m and 1.8 rad/s (the authors' scene); the
    datasheet's XM430 swings a leg more than twice as fast."""

    def fastest(env):
        q0 = K.standing_pose()
        target = q0 + np.where(np.arange(18) % 3 == 0, 0.6, 0.0)  # every TC 0.6 rad forward
        speed, torque = 0.0, 0.0
        for i in range(20):
            info = env.step(target if i < 10 else q0)[4]
            speed = max(speed, float(np.abs(env.data.qvel[6:]).max()))
            torque = max(torque, float(np.abs(info["joint_torque"]).max()))
        return speed, torque

    paper = gym.make("gollum/MORF-papersim-v0").unwrapped
    paper.reset(seed=0)
    assert paper.servo.name == "paper-sim"
    speed, torque = fastest(paper)
    assert speed < 1.8 * 1.1 and torque == pytest.approx(4.8)
    speed, torque = fastest(fresh())
    assert speed > 2 * 1.8 and torque == pytest.approx(4.1)
    # a profile of one's own: the datasheet's gains, the paper-sim's cap
    capped = replace(SERVOS["datasheet"], name="capped", no_load_speed=1.8)
    env = MorfEnv(servo=capped)
    env.reset(seed=0)
    assert env.servo is capped
    speed, _ = fastest(env)
    assert speed < 1.8 * 1.1
    with pytest.raises(ValueError, match="unknown servo profile 'ideal'"):
        MorfEnv(servo="ideal")


def test_the_held_out_sequence_mixes_what_the_others_keep_apart():
    """``held-out`` (chosen after the defaults, tuned on nothing) mixes a
    command, a ground and a fault within one condition, in segments of
    lengths no other sequence has, and every one of its conditions walks."""
    from gollum.envs.conditions import PRESETS
    from gollum.experiments.continual import segments
    from gollum.experiments.presets import default_config

    held = default_config("held-out")
    assert held.learner.reward == "speed"
    parts = segments(held.schedule)
    lengths = {s.end - s.start for s in parts}
    others = {
        s.end - s.start
        for name, schedule in PRESETS.items()
        if name not in ("held-out", "flat")
        for s in segments(schedule)
    }
    assert lengths - others, "some segment length no other sequence has"
    mixed = [
        c
        for c in (s.condition for s in parts)
        if sum([c.terrain != "flat", c.slope_deg != 0, bool(c.frozen or c.legs_lost)]) >= 1
        and (c.command != "forward" or c.frozen)
    ]
    assert len(mixed) >= 3
    for s in parts:
        env = MorfEnv(**s.condition.to_dict())
        env.reset(seed=0)
        for _ in range(5):
            _, _, terminated, _, _ = env.step(np.zeros(env.action_space.shape))
        assert not terminated
        env.close()
