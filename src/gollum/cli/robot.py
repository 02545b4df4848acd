"""Driving a robot: sim (fixed policies or a network), and MORF over ROS:
ros-sim, ros-link, ros-learn, ros-run.

Each command's arguments sit right above its handler; the handler parses
and calls one library function (docs/developer.md).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from gollum.cli import common


def _sim_arguments(p: argparse.ArgumentParser) -> None:
    common.env_arg(p)
    common.condition_args(p)
    p.add_argument(
        "--policy",
        default="gait",
        help="gait (the robot's scripted gait: MORF's tripod), stand, or a saved network .npz"
        " (default: gait)",
    )
    p.add_argument("--seconds", type=common.positive, default=5.0, help="duration (s)")
    p.add_argument("--video", help="write a .gif or .mp4 from the tracking camera")
    p.add_argument("--width", type=int, default=480, help="video frame width (pixels)")
    p.add_argument("--height", type=int, default=360, help="video frame height (pixels)")


def _sim(args: argparse.Namespace) -> int:
    from gollum.sim import simulate

    condition = common.condition(args)
    video = Path(args.video) if args.video else None
    size = (args.width, args.height)
    result = simulate(condition, args.policy, args.seconds, video, size, args.env)
    print(f"{condition.label}: {result.speed_cm_s:.1f} cm/s over {result.seconds:g} s")
    if result.video:
        print(f"video: {result.video}")
    return 0


def _ros_sim_arguments(p: argparse.ArgumentParser) -> None:
    common.condition_args(p)
    p.add_argument("--seed", type=int, default=0, help=common.SEED_HELP)
    p.add_argument("--seconds", type=float, help="stop after this much ROS time (default: never)")
    p.add_argument("--stats", help="write the control loop's jitter/latency/drops here (JSON)")
    p.add_argument(
        "--namespace",
        default="",
        help="serve the robot's topics under this namespace (/robot: /robot/morf/imu …), for "
        "`gollum ros-link` to relay (default: MORF's own topics)",
    )


def _ros_sim(args: argparse.Namespace) -> int:
    from gollum.envs.morf.ros_sim import serve

    stats = Path(args.stats) if args.stats else None
    out = serve(
        common.condition(args),
        args.seed,
        seconds=args.seconds,
        stats=stats,
        namespace=args.namespace,
    )
    print(
        f"served {out['steps']} commands; jitter p99 {out['jitter_ms']['p99']:.2f} ms, "
        f"latency p99 {out['latency_ms']['p99']:.2f} ms, dropped {out['dropped']}"
    )
    return 0


def _ros_link_arguments(p: argparse.ArgumentParser) -> None:
    from gollum.envs.morf.ros_link import LINKS

    p.add_argument(
        "--profile",
        choices=tuple(LINKS),
        help="a measured link: "
        + ", ".join(
            f"{name} ({link.delay_ms:g} ± {link.jitter_ms:g} ms, {100 * link.loss:g} %% lost)"
            for name, link in LINKS.items()
        )
        + "; --delay-ms, --jitter-ms and --loss override it",
    )
    p.add_argument("--delay-ms", type=float, help="mean one-way delay (ms)")
    p.add_argument("--jitter-ms", type=float, help="its standard deviation (ms)")
    p.add_argument("--loss", type=float, help="probability a message is lost")
    p.add_argument(
        "--namespace", default="/robot", help="where the robot serves its topics (default: /robot)"
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the drawn delays and losses")
    p.add_argument("--stats", help="write what was relayed, lost and reordered here (JSON)")


def _ros_link(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from gollum.envs.morf.ros_link import LINKS, Link, serve_link

    given = {"delay_ms": args.delay_ms, "jitter_ms": args.jitter_ms, "loss": args.loss}
    link = replace(
        LINKS[args.profile] if args.profile else Link(),
        **{k: v for k, v in given.items() if v is not None},
    )
    stats = Path(args.stats) if args.stats else None
    out = serve_link(link, args.namespace, args.seed, stats)
    for topic, n in out["topics"].items():
        print(
            f"{topic}: {n['delivered']} of {n['sent']} relayed, {n['lost']} lost, "
            f"{n['reordered']} reordered"
        )
    return 0


def _ros_learn_arguments(p: argparse.ArgumentParser) -> None:
    common.tensorboard_arg(p)
    p.add_argument("--out", required=True, help="run directory; given again, the run resumes")
    p.add_argument("--episodes", type=common.count, default=200, help=common.EPISODES_HELP)
    p.add_argument("--seed", type=int, default=0, help=common.SEED_HELP)


def _ros_learn(args: argparse.Namespace) -> int:
    from gollum.hardware.run import ros_learn

    directory = ros_learn(Path(args.out), args.episodes, args.seed, common.logs(args))
    print(f"run: {directory}\nreport: {directory / 'report.html'}")
    return 0


def _ros_run_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("network", help="network .npz or run directory")
    p.add_argument("--seconds", type=common.positive, default=10.0, help="how long to drive (s)")


def _ros_run(args: argparse.Namespace) -> int:
    from gollum.hardware.run import ros_run
    from gollum.network import Policy

    speed = ros_run(Policy.load(args.network), args.seconds)
    print(f"ran {args.seconds:.1f} s over ROS: {speed:.2f} cm/s")
    return 0


COMMANDS = (
    common.Command(
        "sim",
        _sim,
        "drive a robot with a fixed policy or a network, optionally filmed",
        _sim_arguments,
    ),
    common.Command(
        "ros-sim",
        _ros_sim,
        "the simulated MORF as a ROS node (real time, 20 Hz)",
        _ros_sim_arguments,
    ),
    common.Command(
        "ros-link",
        _ros_link,
        "an emulated network link (delay, jitter, loss) between the learner and a robot",
        _ros_link_arguments,
    ),
    common.Command(
        "ros-learn",
        _ros_learn,
        "learn online on a robot over ROS (MORF's topics)",
        _ros_learn_arguments,
    ),
    common.Command(
        "ros-run",
        _ros_run,
        "drive a robot over ROS with a trained network (no learning)",
        _ros_run_arguments,
    ),
)
"""This module's commands, in the order ``gollum --help`` lists them."""
