"""The methods side by side: compare, tune, interpret (XAI), convert-controller.

Each command's arguments sit right above its handler; the handler parses
and calls one library function (docs/developer.md).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from gollum.cli import common
from gollum.envs import DEFAULT_ROBOT


def _results_file(out: str, name: str) -> Path:
    """``--out`` of a comparison or search: a ``.json`` file, or a folder
    (existing, or a name without a suffix) that receives ``name``."""
    path = Path(out)
    if path.is_dir() or not path.suffix:
        return path / name
    if path.suffix != ".json":
        raise ValueError(f"--out must be a .json file or a folder, got {out!r}")
    return path


def _metrics_table(rows: dict[str, dict[str, float]], note: str) -> str:
    """XAI metrics as a table, 4 significant digits (small errors stay visible)."""
    keys = list(next(iter(rows.values())))
    lines = [f"{'controller':12s}" + "".join(f"{k:>14s}" for k in keys) + f"   ({note})"]
    for m, values in rows.items():
        lines.append(f"{m:12s}" + "".join(f"{values[k]:14.4g}" for k in keys))
    return "\n".join(lines)


def _compare_arguments(p: argparse.ArgumentParser) -> None:
    common.backend_args(p)
    common.env_arg(p)
    p.add_argument("--methods", default=common.all_methods(), help="comma-separated methods")
    p.add_argument("--seeds", type=common.count, default=5, help="seeds 0…N−1")
    p.add_argument("--episodes", type=common.count, default=200, help=common.EPISODES_HELP)
    p.add_argument(
        "--workers", type=common.count, default=os.cpu_count() or 1, help="runs at once (processes)"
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
    p.add_argument(
        "--tensorboard",
        metavar="DIR",
        help="also log each run to TensorBoard in DIR/<method>_seed<seed>: speed and power per "
        "episode, and PPO's and DroQ's own SB3 logs (needs the tensorboard extra)",
    )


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
        tensorboard=Path(args.tensorboard) if args.tensorboard else None,
    )
    print(table(result))
    print(f"written: {out} and {out.with_suffix('.png')}")
    return 0


def _tune_arguments(p: argparse.ArgumentParser) -> None:
    common.backend_args(p)
    common.env_arg(p)
    p.add_argument("--methods", default=common.all_methods(), help="comma-separated methods")
    p.add_argument("--seeds", default="100,101", help="tuning seeds (not the comparison's 0…n−1)")
    p.add_argument("--episodes", type=common.count, default=200, help=common.EPISODES_HELP)
    p.add_argument(
        "--workers", type=common.count, default=os.cpu_count() or 1, help="runs at once (processes)"
    )
    p.add_argument(
        "--out", default="runs/tune_flat.json", help="results JSON, or a folder receiving tune.json"
    )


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


def _interpret_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("target", nargs="?", help="network.npz, run dir, or a gollum compare folder")
    p.add_argument(
        "--compare", action="store_true", help="every method's controllers (trained if missing)"
    )
    p.add_argument("--controllers", help="gollum compare's controllers (default: OUT/controllers)")
    p.add_argument(
        "--methods", default=common.all_methods(), help="comma-separated methods (--compare)"
    )
    p.add_argument("--seeds", type=common.count, default=5, help="seeds 0…N−1 (--compare)")
    p.add_argument(
        "--episodes", type=common.count, default=200, help="training budget of missing ones"
    )
    p.add_argument(
        "--out",
        default="runs/interpret",
        help="folder receiving the metrics: xai.json of one controller, xai_compare.json "
        "and its figure with --compare",
    )
    p.add_argument("--env", help="the robot (default: the run's, else gollum/MORF-v0)")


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
    trace = evaluate(rollout(method, folder, args.env or common.robot_of(folder)))
    metrics = {k: float(v) for k, v in as_dict(trace).items()}
    print(_metrics_table({method: metrics}, str(p)))
    from gollum.atomic import write_json

    out = write_json(
        Path(args.out) / "xai.json", {"controller": str(p), "method": method, **metrics}
    )
    print(f"written: {out}")
    return 0


def _convert_controller_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "folder", help="a controller folder holding ppo.zip (+ vecnormalize.pkl) or droq.zip"
    )
    p.add_argument(
        "--trust",
        action="store_true",
        help="required: converting unpickles the old files, which can run code; "
        "only for files you made or trust",
    )


def _convert_controller(args: argparse.Namespace) -> int:
    from gollum.baselines.saved import PICKLED, convert

    folder = Path(args.folder)
    found = [a for a, names in PICKLED.items() if (folder / names[0]).is_file()]
    if not found:
        raise FileNotFoundError(f"{folder} holds no ppo.zip or droq.zip to convert")
    for algorithm in found:
        print(f"converted: {convert(folder, algorithm, args.trust)}")
    return 0


COMMANDS = (
    common.Command(
        "compare",
        _compare,
        "GOLLUM vs CPG-RBF + PI^BB, DNN + PPO, DNN + DroQ (flat floor)",
        _compare_arguments,
    ),
    common.Command(
        "tune", _tune, "the same small grid search for every method (flat floor)", _tune_arguments
    ),
    common.Command(
        "interpret",
        _interpret,
        "XAI metrics of a controller, or --compare all methods",
        _interpret_arguments,
    ),
    common.Command(
        "convert-controller",
        _convert_controller,
        "rewrite a PPO/DroQ controller folder of an older gollum (pickles) without pickles",
        _convert_controller_arguments,
    ),
)
"""This module's commands, in the order ``gollum --help`` lists them."""
