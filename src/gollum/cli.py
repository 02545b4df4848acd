"""The ``gollum`` command. Thin: each subcommand parses and calls one function."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path


def _demo(args: argparse.Namespace) -> int:
    from gollum.demo import network_demo

    path = network_demo(Path(args.out))
    print(f"neural-activity figure: {path}")
    return 0


def _sim(args: argparse.Namespace) -> int:
    from gollum.envs.conditions import Condition
    from gollum.sim import simulate

    frozen = tuple(j for j in args.frozen.split(",") if j)
    condition = Condition(args.terrain, args.slope, frozen)
    video = Path(args.video) if args.video else None
    result = simulate(condition, args.policy, args.seconds, video, (args.width, args.height))
    print(f"{condition.label}: {result.speed_cm_s:.1f} cm/s over {result.seconds:g} s")
    if result.video:
        print(f"video: {result.video}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = argparse.ArgumentParser(
        prog="gollum",
        description="GOLLUM: growable, interpretable neural control for online locomotion.",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="run the main demonstration")
    demo.add_argument("--out", default="runs/demo", help="output directory (default: runs/demo)")
    demo.set_defaults(func=_demo)

    sim = sub.add_parser("sim", help="drive the MORF robot with a fixed policy, optionally filmed")
    sim.add_argument(
        "--terrain",
        default="flat",
        help="flat, thin_mat, thick_sponge, rough_paver, inclined_paver or gravel (default: flat)",
    )
    sim.add_argument("--slope", type=float, default=0.0, help="slope in degrees (default: 0)")
    sim.add_argument("--frozen", default="", help="comma-separated frozen joints, e.g. RF2")
    sim.add_argument(
        "--policy",
        default="tripod",
        help="tripod, stand, or a saved network .npz (default: tripod)",
    )
    sim.add_argument("--seconds", type=float, default=5.0, help="duration (default: 5)")
    sim.add_argument("--video", help="write a .gif or .mp4 from the tracking camera")
    sim.add_argument("--width", type=int, default=480)
    sim.add_argument("--height", type=int, default=360)
    sim.set_defaults(func=_sim)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``gollum`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (ValueError, OSError) as e:
        print(f"gollum: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
