"""Programming by demonstration: demo-record, imitate.

Each command's arguments sit right above its handler; the handler parses
and calls one library function (docs/developer.md).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from gollum.cli import common


def _demo_record_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--motion",
        required=True,
        help="morf-showcase, pusher-showcase, or a .csv/.npz demonstration replayed as targets",
    )
    p.add_argument("--env", help="the robot (default: the motion's)")
    p.add_argument("--seed", type=int, default=0, help=common.SEED_HELP)
    p.add_argument("--out", required=True, help="demonstration file (.csv or .npz)")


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


def _imitate_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("demo", help="demonstration file (.csv or .npz)")
    p.add_argument("--out", required=True, help="run directory")
    p.add_argument("--env", help="the robot (default: the one the demonstration names)")
    p.add_argument("--tolerance", type=float, default=0.05, help="RMS target (rad, default 0.05)")
    p.add_argument("--iterations", type=int, default=20, help="most replay refinements")
    p.add_argument("--no-video", action="store_true", help="skip the video of the replay")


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


COMMANDS = (
    common.Command(
        "demo-record",
        _demo_record,
        "record a demonstration: a robot's joint states while a scripted motion moves it",
        _demo_record_arguments,
    ),
    common.Command(
        "imitate",
        _imitate,
        "fit GOLLUM to a demonstration, replay it and film it",
        _imitate_arguments,
    ),
)
"""This module's commands, in the order ``gollum --help`` lists them."""
