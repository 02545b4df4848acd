"""The ``gollum`` command. Thin: each subcommand parses and calls one function."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from gollum.envs import DEFAULT_ROBOT, ENVS, registered_id


def _overrides(pairs: list[str]) -> dict[str, Any]:
    """``key=value`` pairs (values parsed as JSON when possible)."""
    out: dict[str, Any] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep:
            raise ValueError(f"--set expects key=value, got {pair!r}")
        try:
            out[key] = json.loads(value)
        except json.JSONDecodeError:
            out[key] = value
    return out


def _configs(pairs: list[str], name: str) -> dict[str, Any]:
    """Profile ``name`` with the ``--set`` pairs on top →
    ``{"learner": LearnerConfig, "network": NetworkConfig}``; a key of
    neither is a clear error."""
    from dataclasses import fields

    from gollum.learning.profiles import profile
    from gollum.network import NetworkConfig

    values = _overrides(pairs)
    net_fields = {f.name for f in fields(NetworkConfig)} - {"constants"}
    network = {k: values.pop(k) for k in list(values) if k in net_fields}
    try:
        learner, net = profile(name).configs(values, network)
    except ValueError as e:
        raise ValueError(f"--set: {e}") from None
    return {"learner": learner, "network": net}


def _count(text: str) -> int:
    """An argparse type: a whole number >= 1 (seeds, episodes, workers)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expects a whole number >= 1, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expects a whole number >= 1, got {text!r}")
    return value


def _positive(text: str) -> float:
    """An argparse type: a finite number > 0 (a factor, seconds)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expects a number > 0, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expects a finite number > 0, got {text!r}")
    return value


def _demo(args: argparse.Namespace) -> int:
    from gollum.demo import learning_demo

    result = learning_demo(Path(args.out), args.episodes, args.seed)
    print(result)
    return 0


def _condition(args: argparse.Namespace) -> Any:  # noqa: ANN401 - a Condition
    from gollum.envs.conditions import Condition

    def names(text: str) -> tuple[str, ...]:
        return tuple(j for j in text.split(",") if j)

    return Condition(args.terrain, args.slope, names(args.frozen), names(args.lost), args.direction)


def _sim(args: argparse.Namespace) -> int:
    from gollum.sim import simulate

    condition = _condition(args)
    video = Path(args.video) if args.video else None
    size = (args.width, args.height)
    result = simulate(condition, args.policy, args.seconds, video, size, args.env)
    print(f"{condition.label}: {result.speed_cm_s:.1f} cm/s over {result.seconds:g} s")
    if result.video:
        print(f"video: {result.video}")
    return 0


CONFIG_DECIDES = (
    "env", "terrain", "slope", "frozen", "lost", "direction", "reward", "episodes", "seed",
    "record_activity", "profile", "set",
)  # fmt: skip
"""The options of ``learn`` that a ``--config`` decides instead."""


def _refuse_with_config(args: argparse.Namespace) -> None:
    """``learn --config`` repeats a run exactly: an option it would ignore is
    an error naming it, not silently dropped."""
    given = [d for d in CONFIG_DECIDES if getattr(args, d) != args.parser.get_default(d)]
    if given:
        names = ", ".join("--" + d.replace("_", "-") for d in given)
        raise ValueError(
            f"--config repeats the run it names exactly, so {names} cannot be given with it "
            "(edit a copy of the config.json instead)"
        )


def _learn(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from gollum.envs.conditions import Schedule
    from gollum.experiments.runner import run_dir_name, run_one, stamp
    from gollum.learning.loop import RunConfig

    condition = _condition(args)
    if args.config:  # repeat a run exactly: its config.json
        from gollum.runs import read_config

        _refuse_with_config(args)
        path = Path(args.config)
        if not path.exists():
            raise ValueError(f"{path}: no such file or run directory")
        settings = read_config(path)  # a RunError naming the file
        try:
            config = RunConfig.from_json(settings)
        except ValueError as e:
            raise ValueError(f"{path}: {e}") from None
        condition = config.schedule.at(0)
    else:
        overrides = _configs(args.set, args.profile)
        config = RunConfig(
            Schedule.constant(condition, args.episodes),
            replace(overrides["learner"], reward=args.reward),
            overrides["network"],
            seed=args.seed,
            env_id=args.env,
            record_activity=args.record_activity,
            profile=args.profile,
        )
    directory = (
        Path(args.out)
        if args.out
        else Path(args.runs)
        / run_dir_name("learn", condition.label, config.seed, stamp(), config.env_id)
    )
    run_one(config, directory, logs=_logs(args))
    final = json.loads((directory / "summary.json").read_text())["final_speed_cm_s"]
    print(f"final speed {final:.2f} cm/s (mean of the last 10 episodes)")
    print(f"run: {directory}\nreport: {directory / 'report.html'}")
    return 0


def _experiment(args: argparse.Namespace) -> int:
    from gollum.experiments.runner import run_experiment

    path = run_experiment(
        args.name,
        args.ablation,
        args.seeds,
        args.workers,
        args.runs,
        args.episodes,
        record_activity=args.record_activity,
        scale=args.scale,
        logs=_logs(args),
        env_id=args.env,
        backend=args.backend,
        address=args.address,
        out=args.out,
        profile=args.profile,
        **_configs(args.set, args.profile),
    )
    print(f"experiment: {path}")
    return 0


def _logs(args: argparse.Namespace) -> Any:  # noqa: ANN401 - a gollum.logs.Logs
    from gollum.logs import Logs

    return Logs(args.tensorboard, args.wandb)


def _resume(args: argparse.Namespace) -> int:
    from gollum.experiments.report import write_report
    from gollum.learning.loop import resume
    from gollum.runs import read_config

    log = _logs(args).open(Path(args.run_dir), read_config(Path(args.run_dir)))
    try:
        run = resume(args.run_dir, on_record=log)
    finally:
        log.close()
    print(f"resumed to episode {run.episode}; report: {write_report(args.run_dir)}")
    return 0


def _report(args: argparse.Namespace) -> int:
    from gollum.experiments.runner import report_folder

    path = Path(args.run_dir)
    if not path.is_dir():
        raise ValueError(f"{path} is not a directory")
    for line in report_folder(path):
        print(line)
    return 0


def _summary(args: argparse.Namespace) -> int:
    from gollum.experiments.runner import seed_dirs
    from gollum.experiments.summary import summary_table

    runs = [r for target in args.runs for r in seed_dirs(Path(target))]
    if not runs:
        raise ValueError(f"no run (a folder with records.csv) in {', '.join(args.runs)}")
    print(summary_table(runs))
    return 0


def _video(args: argparse.Namespace) -> int:
    from gollum.sim import film_run

    out = Path(args.out) if args.out else None
    print(f"video: {film_run(Path(args.run_dir), args.seconds, out, args.activity)}")
    return 0


def _results(args: argparse.Namespace) -> int:
    from gollum.experiments.results import refresh_benchmark_sections, write_results

    runs = Path(args.runs)
    out = Path(args.out) if args.out else runs / "results.md"
    bench = Path(args.benchmarks) if args.benchmarks else None
    if args.benchmarks_only:
        path = refresh_benchmark_sections(out, bench or runs.parent / "benchmarks" / "results")
    else:
        path = write_results(runs, out, bench)
    print(f"results: {path}")
    return 0


def _network(path: str):  # noqa: ANN202
    """A network from a file or a run directory (its network.npz)."""
    from gollum.network import load

    p = Path(path)
    return load(p / "network.npz" if p.is_dir() else p)


def _robot_of(directory: Path) -> str:
    """The robot of a run directory (its ``config.json``), else the default one."""
    from gollum.runs import read_config

    config = directory / "config.json"
    if not config.is_file():
        return DEFAULT_ROBOT
    return registered_id(str(read_config(config)["env_id"]), str(config))


def _observation_names(target: Path, n: int) -> tuple[str, ...] | None:
    """The names of the ``n`` inputs the network reads: its run's env's
    observation parts (``observation_structure``; the default robot for a
    bare network file), with or without the command inputs; None if neither fits."""
    from gollum.envs import feedback_names, make_env

    for commands in (False, True):
        try:
            env = make_env(_robot_of(target), commands=commands)
        except ValueError:  # a robot without command inputs
            continue
        names = feedback_names(getattr(env, "observation_structure", {}), n)
        env.close()
        if names:
            return names
    return None


def _explain(args: argparse.Namespace) -> int:
    from gollum.demonstration.run import SUMMARY
    from gollum.interpret.behavior_model import explain

    net = _network(args.target)
    target = Path(args.target)
    out = Path(args.out) if args.out else (target if target.is_dir() else target.parent) / "explain"
    names = _observation_names(target, net.n_feedback)
    sequence = None
    if (target / SUMMARY).is_file():  # a run of `gollum imitate`: cues and taught order
        taught = json.loads((target / SUMMARY).read_text())
        names, sequence = tuple(taught["context_names"]), taught["sequence"]
    model = explain(net, out, names, sequence)
    print(f"{len(model['skills'])} skill(s), {len(model['transitions'])} transitions: {out}")
    for s in model["skills"]:
        print(f"  skill {s['id']}: τ {s['tau']:.3f}, {s['cycle_steps']:.1f} steps per cycle")
    return 0


def _demo_record(args: argparse.Namespace) -> int:
    from gollum.demonstration import MOTIONS, load, record, save
    from gollum.demonstration.run import make_robot

    motion: Any
    if args.motion in MOTIONS:
        motion = MOTIONS[args.motion]
        env_id = args.env or motion.env_id
    elif Path(args.motion).suffix in (".csv", ".npz"):
        motion = load(args.motion)
        env_id = args.env or motion.env_id
    else:
        raise ValueError(
            f"--motion must be one of {', '.join(MOTIONS)} or a .csv/.npz demonstration "
            f"to replay, got {args.motion!r}"
        )
    if not env_id:
        raise ValueError("say which robot to record with --env")
    demo = record(make_robot(env_id), motion, args.seed)
    path = save(demo, args.out)
    seconds = demo.time[-1] - demo.time[0]
    print(f"recorded {demo.n_samples} samples ({seconds:.1f} s) of {env_id}: {path}")
    return 0


def _imitate(args: argparse.Namespace) -> int:
    from gollum.demonstration import ImitationConfig
    from gollum.demonstration.run import imitate_run

    cfg = ImitationConfig(tolerance=args.tolerance, iterations=args.iterations)
    info = imitate_run(args.demo, args.out, args.env, not args.no_video, cfg)
    print(
        f"{info['subnetworks']} subnetwork(s), {info['iterations']} replay refinement(s), "
        f"fitted in {info['fit_seconds']:.1f} s ({info['total_seconds']:.1f} s with replays)"
    )
    for s in info["segments"]:
        print(
            f"  {s['segment']:<14} skill {s['skill']}  RMS {s['rms_rad']:.4f} rad "
            f"(worst joint {s['worst_joint_rms_rad']:.3f})"
        )
    print(f"run: {args.out}")
    return 0


def _ros_sim(args: argparse.Namespace) -> int:
    from gollum.envs.morf.ros_sim import serve

    stats = Path(args.stats) if args.stats else None
    out = serve(_condition(args), args.seed, seconds=args.seconds, stats=stats)
    print(
        f"served {out['steps']} commands; jitter p99 {out['jitter_ms']['p99']:.2f} ms, "
        f"latency p99 {out['latency_ms']['p99']:.2f} ms, dropped {out['dropped']}"
    )
    return 0


def _ros_learn(args: argparse.Namespace) -> int:
    from gollum.hardware.run import ros_learn

    directory = ros_learn(Path(args.out), args.episodes, args.seed, _logs(args))
    print(f"run: {directory}\nreport: {directory / 'report.html'}")
    return 0


def _ros_run(args: argparse.Namespace) -> int:
    from gollum.hardware.run import ros_run
    from gollum.network import Policy

    speed = ros_run(Policy.load(args.network), args.seconds)
    print(f"ran {args.seconds:.1f} s over ROS: {speed:.2f} cm/s")
    return 0


def _merge(args: argparse.Namespace) -> int:
    from gollum.interpret.modify import merge
    from gollum.network import save

    skills = [int(s) for s in args.skills.split(",")] if args.skills else None
    merged = merge(_network(args.base), _network(args.other), skills)
    print(f"merged network ({merged.n_subnetworks} skills): {save(merged, args.out)}")
    return 0


def _retime(args: argparse.Namespace) -> int:
    from gollum.interpret.modify import retime
    from gollum.network import save

    path = save(retime(_network(args.target), args.tau, args.skill), args.out)
    which = "every skill" if args.skill is None else f"skill {args.skill}"
    print(f"retimed network ({which} at tau={args.tau}): {path}")
    return 0


def _interpret(args: argparse.Namespace) -> int:
    if args.compare:
        from gollum.experiments.xai import compare

        result = compare(
            args.seeds,
            args.episodes,
            Path(args.out),
            Path(args.controllers) if args.controllers else None,
            tuple(args.methods.split(",")),
            args.env or DEFAULT_ROBOT,
        )
        means = {
            m: {k: float(sum(v) / len(v)) for k, v in values.items()}
            for m, values in result["metrics"].items()
        }
        print(_metrics_table(means, f"mean of {args.seeds} seeds"))
        print(f"written: {Path(args.out) / 'xai_compare.json'}")
        return 0
    if not args.target:
        raise ValueError("give a network, a run directory or a controller folder, or --compare")
    from gollum.experiments.methods import GOLLUM, METHODS, rollout
    from gollum.interpret.metrics import as_dict, evaluate

    p = Path(args.target)
    if p.is_file():
        method, folder = GOLLUM.name, p.parent
        if p.name != GOLLUM.controller:
            raise ValueError(f"{p}: expected a {GOLLUM.controller} or a folder")
    else:
        found = [m.name for m in METHODS.values() if (p / m.controller).exists()]
        if not found:
            from gollum.baselines.saved import refuse_pickles

            refuse_pickles(p)
            files = sorted(m.controller for m in METHODS.values())
            raise FileNotFoundError(f"{p} holds none of {files}")
        method, folder = found[0], p
    trace = evaluate(rollout(method, folder, args.env or _robot_of(folder)))
    metrics = {k: float(v) for k, v in as_dict(trace).items()}
    print(_metrics_table({method: metrics}, str(p)))
    from gollum.atomic import write_json

    out = write_json(
        Path(args.out) / "xai.json", {"controller": str(p), "method": method, **metrics}
    )
    print(f"written: {out}")
    return 0


def _convert_controller(args: argparse.Namespace) -> int:
    from gollum.baselines.saved import PICKLED, convert

    folder = Path(args.folder)
    found = [a for a, names in PICKLED.items() if (folder / names[0]).is_file()]
    if not found:
        raise FileNotFoundError(f"{folder} holds no ppo.zip or droq.zip to convert")
    for algorithm in found:
        print(f"converted: {convert(folder, algorithm, args.trust)}")
    return 0


def _metrics_table(rows: dict[str, dict[str, float]], note: str) -> str:
    """XAI metrics as a table, 4 significant digits (small errors stay visible)."""
    keys = list(next(iter(rows.values())))
    lines = [f"{'controller':12s}" + "".join(f"{k:>14s}" for k in keys) + f"   ({note})"]
    for m, values in rows.items():
        lines.append(f"{m:12s}" + "".join(f"{values[k]:14.4g}" for k in keys))
    return "\n".join(lines)


EXTRAS = {
    "baselines": ("torch", "stable_baselines3"),
    "tensorboard": ("tensorboard", "tensorboardX"),
    "ray": ("ray",),
    "wandb": ("wandb",),
    "stats": ("rliable", "arch", "pandas"),
}
"""The optional dependencies (pyproject.toml's extras) by the modules they bring."""
SEED_HELP = "the random seed of the learner, its exploration and the robot's start"
EPISODES_HELP = (
    "episodes to learn; a GOLLUM episode is 30 control steps (1.5 s at 20 Hz) and one "
    "learning update, with no reset in between (a Gymnasium episode runs from a reset to "
    "termination)"
)


class _Help(argparse.HelpFormatter):
    """Every option's help ends with its default, where it has one."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        d = action.default
        empty = d is None or d is False or d in ([], "", argparse.SUPPRESS)
        if action.option_strings and not empty and "default" not in text:
            text += " (default: %(default)s)"
        return text


def _results_file(out: str, name: str) -> Path:
    """``--out`` of a comparison or search: a ``.json`` file, or a folder
    (existing, or a name without a suffix) that receives ``name``."""
    path = Path(out)
    if path.is_dir() or not path.suffix:
        return path / name
    if path.suffix != ".json":
        raise ValueError(f"--out must be a .json file or a folder, got {out!r}")
    return path


def _compare(args: argparse.Namespace) -> int:
    from gollum.experiments.compare import run_comparison, table
    from gollum.experiments.tuning import chosen_settings

    settings = chosen_settings(Path(args.settings)) if args.settings else None
    if settings is not None:
        print(f"settings from {args.settings}: {settings}")
    result = run_comparison(
        tuple(args.methods.split(",")),
        args.seeds,
        args.episodes,
        args.workers,
        out := _results_file(args.out, "compare.json"),
        settings=settings,
        backend=args.backend,
        address=args.address,
        env_id=args.env,
        rerun=args.rerun,
    )
    print(table(result))
    print(f"written: {out} and {out.with_suffix('.png')}")
    return 0


def _tune(args: argparse.Namespace) -> int:
    from gollum.experiments.tuning import table, tune

    seeds = tuple(int(x) for x in args.seeds.split(","))
    result = tune(
        tuple(args.methods.split(",")),
        seeds,
        args.episodes,
        args.workers,
        out := _results_file(args.out, "tune.json"),
        args.backend,
        args.address,
        args.env,
    )
    print(table(result))
    print(f"written: {out}")
    return 0


def _activity(args: argparse.Namespace) -> int:
    from gollum.viz.activity import run_activity

    first, _, last = args.episodes.partition(":")
    if not first.isdigit() or not (last or first).isdigit() or int(last or first) < int(first):
        raise ValueError(f"--episodes expects A:B with A <= B, got {args.episodes!r}")
    print(f"figure: {run_activity(args.run_dir, int(first), int(last or first))}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    from gollum.experiments.presets import ABLATIONS, EXPERIMENTS

    parser = argparse.ArgumentParser(
        prog="gollum",
        description="GOLLUM: growable, interpretable neural control for online locomotion.",
    )
    parser.add_argument(
        "--debug", action="store_true", help="show the Python traceback of an error"
    )
    parser.add_argument(
        "--allow-import",
        action="append",
        default=[],
        metavar="MODULE",
        help="let env ids MODULE:Name-v0 read from files (a run's config.json, a "
        "demonstration) import MODULE, which you trust; ids typed with --env may always "
        "(repeatable; docs/reliability.md)",
    )
    from gollum.experiments.methods import METHODS
    from gollum.rewards import REWARDS
    from gollum.version import __version__

    all_methods = ",".join(METHODS)
    parser.add_argument("--version", action="version", version=f"gollum {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    def cmd(name: str, func, text: str) -> argparse.ArgumentParser:  # noqa: ANN001
        p = sub.add_parser(name, help=text, description=text, formatter_class=_Help)
        p.set_defaults(func=func, parser=p)
        return p

    def condition_args(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--terrain",
            default="flat",
            help="flat, thin_mat, thick_sponge, "
            "rough_paver, inclined_paver or gravel (default: flat)",
        )
        p.add_argument("--slope", type=float, default=0.0, help="slope in degrees (default: 0)")
        p.add_argument("--frozen", default="", help="comma-separated frozen joints, e.g. RF2")
        p.add_argument("--lost", default="", help="comma-separated lost legs, e.g. LM,RM")
        p.add_argument(
            "--direction",
            default="forward",
            choices=("forward", "backward", "left", "right"),
            help="commanded direction: walk forward or backward, turn left or right",
        )

    def backend_args(p: argparse.ArgumentParser) -> None:
        from gollum.experiments.backends import add_arguments

        add_arguments(p, workers=False)

    def env_arg(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--env",
            default=DEFAULT_ROBOT,
            help=f"the robot: {', '.join(ENVS)}, or MODULE:ID of your own (a Gymnasium env "
            "meeting the contract of docs/robots.md, registered by MODULE)",
        )

    def tensorboard_arg(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--tensorboard",
            metavar="DIR",
            help="also log every record field as TensorBoard scalars, one event file per run "
            "in DIR/<run name> (needs the tensorboard extra)",
        )
        p.add_argument(
            "--wandb",
            metavar="PROJECT",
            help="also log every record field to a Weights & Biases run in PROJECT, offline "
            "unless WANDB_MODE says otherwise (needs the wandb extra)",
        )

    def set_arg(p: argparse.ArgumentParser) -> None:
        from gollum.learning.profiles import DEFAULT_PROFILE, PROFILES

        p.add_argument(
            "--profile",
            choices=list(PROFILES),
            default=DEFAULT_PROFILE,
            help="the named mechanism: gollum (this project's, default), paper (as the paper "
            "writes it), authors-code (where the authors' code differs); docs/learning.md",
        )
        p.add_argument(
            "--set",
            action="append",
            default=[],
            metavar="KEY=VALUE",
            help="override a LearnerConfig or NetworkConfig field on top of the profile, "
            "e.g. tau=0.25 (repeatable)",
        )

    p = cmd("demo", _demo, "learn to walk on the flat floor and write the report (make demo)")
    p.add_argument("--out", default="runs/demo", help="run directory (default: runs/demo)")
    p.add_argument("--episodes", type=_count, default=200, help=EPISODES_HELP)
    p.add_argument("--seed", type=int, default=0, help=SEED_HELP)

    p = cmd("learn", _learn, "one learning run on a chosen condition")
    tensorboard_arg(p)
    env_arg(p)
    condition_args(p)
    p.add_argument(
        "--reward",
        choices=list(REWARDS),
        default="speed",
        help="speed (progress, m/s) or cot (inverse cost of transport) (default: speed)",
    )
    p.add_argument("--episodes", type=_count, default=200, help=EPISODES_HELP)
    p.add_argument("--seed", type=int, default=0, help=SEED_HELP)
    p.add_argument("--runs", default="runs", help="parent of the run directory")
    p.add_argument(
        "--out", help="run directory (default: RUNS/learn__<robot>__<condition>__<seed>__<time>)"
    )
    p.add_argument(
        "--config",
        help="a run's config.json (or such a JSON file): repeat that run exactly; "
        "the condition, episode, seed, profile and --set options cannot be given with it",
    )
    p.add_argument(
        "--record-activity",
        action="store_true",
        help="keep every step's layer signals (for `gollum activity`)",
    )
    set_arg(p)

    p = cmd("experiment", _experiment, "one of the paper's experiments, over seeds")
    tensorboard_arg(p)
    env_arg(p)
    backend_args(p)
    p.add_argument(
        "--out",
        help="experiment directory; given again after a stop, finished runs are kept and "
        "started ones resume (default: RUNS/<experiment>__<ablation>__<time>)",
    )
    p.add_argument("name", choices=EXPERIMENTS, help="the experiment (docs/experiments.md)")
    p.add_argument(
        "--ablation",
        choices=list(ABLATIONS),
        default="none",
        help="a variant of GOLLUM or a method of the field (docs/experiments.md)",
    )
    p.add_argument("--seeds", type=_count, default=1, help="seeds 0…N−1")
    p.add_argument(
        "--workers",
        type=_count,
        default=os.cpu_count() or 1,
        help="parallel processes (default: cores)",
    )
    p.add_argument(
        "--episodes",
        type=int,
        help="cut the schedule here; later conditions are dropped (default: the paper's)",
    )
    p.add_argument(
        "--scale",
        type=_positive,
        help="stretch every segment by this factor, keeping every condition (e.g. 0.1)",
    )
    p.add_argument("--runs", default="runs", help="where run directories go")
    p.add_argument("--record-activity", action="store_true", help="keep every step's layer signals")
    set_arg(p)

    p = cmd("compare", _compare, "GOLLUM vs CPG-RBF + PI^BB, DNN + PPO, DNN + DroQ (flat floor)")
    backend_args(p)
    env_arg(p)
    p.add_argument("--methods", default=all_methods, help="comma-separated methods")
    p.add_argument("--seeds", type=_count, default=5, help="seeds 0…N−1")
    p.add_argument("--episodes", type=_count, default=200, help=EPISODES_HELP)
    p.add_argument(
        "--workers", type=_count, default=os.cpu_count() or 1, help="runs at once (processes)"
    )
    p.add_argument(
        "--out",
        default="runs/compare_flat.json",
        help="results JSON (a figure .png beside it), or a folder receiving compare.json",
    )
    p.add_argument(
        "--settings", help="a gollum tune JSON: each tuned method runs its chosen settings"
    )
    p.add_argument(
        "--rerun", action="store_true", help="run again the seeds OUT already holds (else kept)"
    )

    p = cmd("tune", _tune, "the same small grid search for every method (flat floor)")
    backend_args(p)
    env_arg(p)
    p.add_argument("--methods", default=all_methods, help="comma-separated methods")
    p.add_argument("--seeds", default="100,101", help="tuning seeds (not the comparison's 0…n−1)")
    p.add_argument("--episodes", type=_count, default=200, help=EPISODES_HELP)
    p.add_argument(
        "--workers", type=_count, default=os.cpu_count() or 1, help="runs at once (processes)"
    )
    p.add_argument(
        "--out", default="runs/tune_flat.json", help="results JSON, or a folder receiving tune.json"
    )

    p = cmd("activity", _activity, "neural-activity figure of a stretch of a recorded run")
    p.add_argument("run_dir")
    p.add_argument("--episodes", required=True, help="A:B, e.g. 150:152")

    p = cmd("resume", _resume, "continue an interrupted run from its checkpoint")
    tensorboard_arg(p)
    p.add_argument("run_dir", help="the run directory")

    p = cmd("report", _report, "write summary, figures and report.html of a run or experiment")
    p.add_argument("run_dir", help="a run directory, or a folder of runs (an experiment)")

    p = cmd("summary", _summary, "a table of runs: robot, speed at marks, power, growths")
    p.add_argument(
        "runs", nargs="+", help="run directories, or folders of runs (mean and CI of several)"
    )

    p = cmd("video", _video, "film a run's trained network on its last condition")
    p.add_argument("run_dir", help="a finished run directory")
    p.add_argument("--seconds", type=_positive, default=5.0, help="length of the film (s)")
    p.add_argument("--out", help="video file (.mp4 or .gif; default RUN_DIR/video.mp4)")
    p.add_argument(
        "--activity",
        action="store_true",
        help="show the network's C and B activity beside the robot",
    )

    p = cmd("results", _results, "the results table (paper's claims vs this project)")
    p.add_argument("--runs", default="runs", help="directory holding experiment directories")
    p.add_argument("--out", help="markdown file to write (default: RUNS/results.md)")
    p.add_argument(
        "--benchmarks", help="benchmark JSON folder (default: benchmarks/results beside RUNS)"
    )
    p.add_argument(
        "--benchmarks-only",
        action="store_true",
        help="rewrite only OUT's sections read from benchmark JSONs (the runs need not be here)",
    )

    p = cmd("explain", _explain, "behaviour model (JSON, DOT, figure) of a network or run")
    p.add_argument("target", help="network .npz or run directory")
    p.add_argument("--out", help="output directory (default: <run>/explain)")

    p = cmd(
        "demo-record",
        _demo_record,
        "record a demonstration: a robot's joint states while a scripted motion moves it",
    )
    p.add_argument(
        "--motion",
        required=True,
        help="morf-showcase, pusher-showcase, or a .csv/.npz demonstration replayed as targets",
    )
    p.add_argument("--env", help="the robot (default: the motion's)")
    p.add_argument("--seed", type=int, default=0, help=SEED_HELP)
    p.add_argument("--out", required=True, help="demonstration file (.csv or .npz)")

    p = cmd("imitate", _imitate, "fit GOLLUM to a demonstration, replay it and film it")
    p.add_argument("demo", help="demonstration file (.csv or .npz)")
    p.add_argument("--out", required=True, help="run directory")
    p.add_argument("--env", help="the robot (default: the one the demonstration names)")
    p.add_argument("--tolerance", type=float, default=0.05, help="RMS target (rad, default 0.05)")
    p.add_argument("--iterations", type=int, default=20, help="most replay refinements")
    p.add_argument("--no-video", action="store_true", help="skip the video of the replay")

    p = cmd("ros-sim", _ros_sim, "the simulated MORF as a ROS node (real time, 20 Hz)")
    condition_args(p)
    p.add_argument("--seed", type=int, default=0, help=SEED_HELP)
    p.add_argument("--seconds", type=float, help="stop after this much ROS time (default: never)")
    p.add_argument("--stats", help="write the control loop's jitter/latency/drops here (JSON)")

    p = cmd("ros-learn", _ros_learn, "learn online on a robot over ROS (MORF's topics)")
    tensorboard_arg(p)
    p.add_argument("--out", required=True, help="run directory; given again, the run resumes")
    p.add_argument("--episodes", type=_count, default=200, help=EPISODES_HELP)
    p.add_argument("--seed", type=int, default=0, help=SEED_HELP)

    p = cmd("ros-run", _ros_run, "drive a robot over ROS with a trained network (no learning)")
    p.add_argument("network", help="network .npz or run directory")
    p.add_argument("--seconds", type=_positive, default=10.0, help="how long to drive (s)")

    p = cmd("merge", _merge, "add skills of another trained network, without training")
    p.add_argument("base", help="network .npz or run directory to add skills to")
    p.add_argument("other", help="network .npz or run directory giving the skills")
    p.add_argument("--skills", help="comma-separated skills of OTHER (default: all)")
    p.add_argument("--out", required=True, help="merged network .npz")

    p = cmd("retime", _retime, "change the walking frequency (tau) of a network")
    p.add_argument("target", help="network .npz or run directory")
    p.add_argument("--tau", type=float, required=True, help="the new τ, in (0, 1)")
    p.add_argument("--skill", type=int, help="retime only this skill (default: every skill)")
    p.add_argument("--out", required=True, help="retimed network .npz")

    p = cmd("interpret", _interpret, "XAI metrics of a controller, or --compare all methods")
    p.add_argument("target", nargs="?", help="network.npz, run dir, or a gollum compare folder")
    p.add_argument(
        "--compare", action="store_true", help="every method's controllers (trained if missing)"
    )
    p.add_argument("--controllers", help="gollum compare's controllers (default: OUT/controllers)")
    p.add_argument("--methods", default=all_methods, help="comma-separated methods (--compare)")
    p.add_argument("--seeds", type=_count, default=5, help="seeds 0…N−1 (--compare)")
    p.add_argument("--episodes", type=_count, default=200, help="training budget of missing ones")
    p.add_argument(
        "--out",
        default="runs/interpret",
        help="folder receiving the metrics: xai.json of one controller, xai_compare.json "
        "and its figure with --compare",
    )
    p.add_argument("--env", help="the robot (default: the run's, else gollum/MORF-v0)")

    p = cmd(
        "convert-controller",
        _convert_controller,
        "rewrite a PPO/DroQ controller folder of an older gollum (pickles) without pickles",
    )
    p.add_argument(
        "folder", help="a controller folder holding ppo.zip (+ vecnormalize.pkl) or droq.zip"
    )
    p.add_argument(
        "--trust",
        action="store_true",
        help="required: converting unpickles the old files, which can run code; "
        "only for files you made or trust",
    )

    p = cmd("sim", _sim, "drive a robot with a fixed policy or a network, optionally filmed")
    env_arg(p)
    condition_args(p)
    p.add_argument(
        "--policy",
        default="gait",
        help="gait (the robot's scripted gait: MORF's tripod), stand, or a saved network .npz"
        " (default: gait)",
    )
    p.add_argument("--seconds", type=_positive, default=5.0, help="duration (s)")
    p.add_argument("--video", help="write a .gif or .mp4 from the tracking camera")
    p.add_argument("--width", type=int, default=480, help="video frame width (pixels)")
    p.add_argument("--height", type=int, default=360, help="video frame height (pixels)")
    return parser


def _extra_needed(e: Exception) -> str:
    """For a missing optional dependency, the extra that brings it ('' else)."""
    if not isinstance(e, ModuleNotFoundError):
        return ""
    named = e.name or str(e).partition("No module named '")[2].rstrip("'")  # lost in a pool
    top = named.split(".")[0]
    extra = next((x for x, modules in EXTRAS.items() if top in modules), None)
    if extra is None:
        return ""
    return (
        f"this needs {top}, of the {extra} extra: pip install 'gollum-locomotion[{extra}]' "
        f"(or -e '.[{extra}]' in a clone)"
    )


def _allow_imports(args: argparse.Namespace) -> None:
    """The modules the user trusts: ``--allow-import``, and the module of an
    id ``module:Name-v0`` typed with ``--env``."""
    from gollum.envs import allow_import

    typed = getattr(args, "env", None) or ""
    module, sep, _ = typed.rpartition(":")
    for m in [*args.allow_import, *([module] if sep else [])]:
        allow_import(m)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``gollum`` console script."""
    args = build_parser().parse_args(argv)
    try:
        _allow_imports(args)
        return int(args.func(args))
    except KeyboardInterrupt:
        print(
            "\ninterrupted: the last checkpoint is kept; continue with `gollum resume RUN_DIR`",
            file=sys.stderr,
        )
        return 130
    except Exception as e:  # one line, never a traceback (unless --debug)
        if args.debug:
            raise
        known = isinstance(e, ValueError | OSError | RuntimeError | ArithmeticError)
        what = str(e) if known else f"{type(e).__name__}: {e} (run with --debug for details)"
        what = _extra_needed(e) or what
        print(
            f"gollum: error: {what.splitlines()[0] if what else type(e).__name__}", file=sys.stderr
        )
        return 2


if __name__ == "__main__":
    sys.exit(main())
