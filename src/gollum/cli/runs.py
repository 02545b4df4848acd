"""Learning runs: demo, learn, experiment, resume, report, summary, video, activity, results.

Each command's arguments sit right above its handler; the handler parses
and calls one library function (docs/developer.md).
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from gollum.cli import common


def _demo_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", default="runs/demo", help="run directory (default: runs/demo)")
    p.add_argument("--episodes", type=common.count, default=200, help=common.EPISODES_HELP)
    p.add_argument("--seed", type=int, default=0, help=common.SEED_HELP)


def _demo(args: argparse.Namespace) -> int:
    from gollum.demo import learning_demo

    result = learning_demo(Path(args.out), args.episodes, args.seed)
    print(result)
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


def _learn_arguments(p: argparse.ArgumentParser) -> None:
    from gollum.rewards import REWARDS

    common.tensorboard_arg(p)
    common.env_arg(p)
    common.condition_args(p)
    p.add_argument(
        "--reward",
        choices=list(REWARDS),
        default="speed",
        help="speed (progress, m/s) or cot (inverse cost of transport) (default: speed)",
    )
    p.add_argument("--episodes", type=common.count, default=200, help=common.EPISODES_HELP)
    p.add_argument("--seed", type=int, default=0, help=common.SEED_HELP)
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
    common.set_arg(p)


def _learn(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from gollum.envs.conditions import Schedule
    from gollum.experiments.runner import run_dir_name, run_one, stamp
    from gollum.learning.loop import RunConfig

    condition = common.condition(args)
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
        overrides = common.configs(args.set, args.profile)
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
    run_one(config, directory, logs=common.logs(args))
    final = json.loads((directory / "summary.json").read_text())["final_speed_cm_s"]
    print(f"final speed {final:.2f} cm/s (mean of the last 10 episodes)")
    print(f"run: {directory}\nreport: {directory / 'report.html'}")
    return 0


def _experiment_arguments(p: argparse.ArgumentParser) -> None:
    from gollum.experiments.presets import ABLATIONS, EXPERIMENTS

    common.tensorboard_arg(p)
    common.env_arg(p)
    common.backend_args(p)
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
    p.add_argument("--seeds", type=common.count, default=1, help="seeds 0…N−1")
    p.add_argument(
        "--workers",
        type=common.count,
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
        type=common.positive,
        help="stretch every segment by this factor, keeping every condition (e.g. 0.1)",
    )
    p.add_argument("--runs", default="runs", help="where run directories go")
    p.add_argument("--record-activity", action="store_true", help="keep every step's layer signals")
    common.set_arg(p)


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
        logs=common.logs(args),
        env_id=args.env,
        backend=args.backend,
        address=args.address,
        out=args.out,
        profile=args.profile,
        **common.configs(args.set, args.profile),
    )
    print(f"experiment: {path}")
    return 0


def _resume_arguments(p: argparse.ArgumentParser) -> None:
    common.tensorboard_arg(p)
    p.add_argument("run_dir", help="the run directory")


def _resume(args: argparse.Namespace) -> int:
    from gollum.experiments.report import write_report
    from gollum.learning.loop import resume
    from gollum.runs import read_config

    log = common.logs(args).open(Path(args.run_dir), read_config(Path(args.run_dir)))
    try:
        run = resume(args.run_dir, on_record=log)
    finally:
        log.close()
    print(f"resumed to episode {run.episode}; report: {write_report(args.run_dir)}")
    return 0


def _report_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("run_dir", help="a run directory, or a folder of runs (an experiment)")


def _report(args: argparse.Namespace) -> int:
    from gollum.experiments.runner import report_folder

    path = Path(args.run_dir)
    if not path.is_dir():
        raise ValueError(f"{path} is not a directory")
    for line in report_folder(path):
        print(line)
    return 0


def _summary_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "runs", nargs="+", help="run directories, or folders of runs (mean and CI of several)"
    )


def _summary(args: argparse.Namespace) -> int:
    from gollum.experiments.runner import seed_dirs
    from gollum.experiments.summary import summary_table

    runs = [r for target in args.runs for r in seed_dirs(Path(target))]
    if not runs:
        raise ValueError(f"no run (a folder with records.csv) in {', '.join(args.runs)}")
    print(summary_table(runs))
    return 0


def _video_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("run_dir", help="a finished run directory")
    p.add_argument("--seconds", type=common.positive, default=5.0, help="length of the film (s)")
    p.add_argument("--out", help="video file (.mp4 or .gif; default RUN_DIR/video.mp4)")
    p.add_argument(
        "--activity",
        action="store_true",
        help="show the network's C and B activity beside the robot",
    )


def _video(args: argparse.Namespace) -> int:
    from gollum.sim import film_run

    out = Path(args.out) if args.out else None
    print(f"video: {film_run(Path(args.run_dir), args.seconds, out, args.activity)}")
    return 0


def _activity_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("run_dir")
    p.add_argument("--episodes", required=True, help="A:B, e.g. 150:152")


def _activity(args: argparse.Namespace) -> int:
    from gollum.viz.activity import run_activity

    first, _, last = args.episodes.partition(":")
    if not first.isdigit() or not (last or first).isdigit() or int(last or first) < int(first):
        raise ValueError(f"--episodes expects A:B with A <= B, got {args.episodes!r}")
    print(f"figure: {run_activity(args.run_dir, int(first), int(last or first))}")
    return 0


def _results_arguments(p: argparse.ArgumentParser) -> None:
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


def _results(args: argparse.Namespace) -> int:
    from gollum.experiments.benchmark_results import refresh_benchmark_sections
    from gollum.experiments.results import write_results

    runs = Path(args.runs)
    out = Path(args.out) if args.out else runs / "results.md"
    bench = Path(args.benchmarks) if args.benchmarks else None
    if args.benchmarks_only:
        if not out.is_file():
            raise ValueError(
                f"{out} does not exist: --benchmarks-only rewrites the benchmark sections of a "
                "results file written before (run `gollum results` without it first)"
            )
        path = refresh_benchmark_sections(out, bench or runs.parent / "benchmarks" / "results")
    else:
        path = write_results(runs, out, bench)
    print(f"results: {path}")
    return 0


COMMANDS = (
    common.Command(
        "demo",
        _demo,
        "learn to walk on the flat floor and write the report (make demo)",
        _demo_arguments,
    ),
    common.Command("learn", _learn, "one learning run on a chosen condition", _learn_arguments),
    common.Command(
        "experiment",
        _experiment,
        "one of the paper's experiments, over seeds",
        _experiment_arguments,
    ),
    common.Command(
        "resume", _resume, "continue an interrupted run from its checkpoint", _resume_arguments
    ),
    common.Command(
        "report",
        _report,
        "write summary, figures and report.html of a run or experiment",
        _report_arguments,
    ),
    common.Command(
        "summary",
        _summary,
        "a table of runs: robot, speed at marks, power, growths",
        _summary_arguments,
    ),
    common.Command(
        "video", _video, "film a run's trained network on its last condition", _video_arguments
    ),
    common.Command(
        "activity",
        _activity,
        "neural-activity figure of a stretch of a recorded run",
        _activity_arguments,
    ),
    common.Command(
        "results",
        _results,
        "the results table (paper's claims vs this project)",
        _results_arguments,
    ),
)
"""This module's commands, in the order ``gollum --help`` lists them."""
