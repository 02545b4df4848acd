"""What the commands share: argument types and groups, the help format,
and the small readers of a command's inputs (a condition, the profile's
configs with ``--set``, a network or run's robot)."""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gollum.envs import DEFAULT_ROBOT, ENVS, registered_id


def overrides(pairs: list[str]) -> dict[str, Any]:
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


def configs(pairs: list[str], name: str) -> dict[str, Any]:
    """Profile ``name`` with the ``--set`` pairs on top →
    ``{"learner": LearnerConfig, "network": NetworkConfig}``; a key of
    neither is a clear error."""
    from dataclasses import fields

    from gollum.learning.profiles import profile
    from gollum.network import NetworkConfig

    values = overrides(pairs)
    net_fields = {f.name for f in fields(NetworkConfig)} - {"constants"}
    network = {k: values.pop(k) for k in list(values) if k in net_fields}
    try:
        learner, net = profile(name).configs(values, network)
    except ValueError as e:
        raise ValueError(f"--set: {e}") from None
    return {"learner": learner, "network": net}


def count(text: str) -> int:
    """An argparse type: a whole number >= 1 (seeds, episodes, workers)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expects a whole number >= 1, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expects a whole number >= 1, got {text!r}")
    return value


def positive(text: str) -> float:
    """An argparse type: a finite number > 0 (a factor, seconds)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expects a number > 0, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expects a finite number > 0, got {text!r}")
    return value


def condition(args: argparse.Namespace) -> Any:  # noqa: ANN401 - a Condition
    from gollum.envs.conditions import Condition

    def names(text: str) -> tuple[str, ...]:
        return tuple(j for j in text.split(",") if j)

    return Condition(args.terrain, args.slope, names(args.frozen), names(args.lost), args.direction)


def logs(args: argparse.Namespace) -> Any:  # noqa: ANN401 - a gollum.logs.Logs
    from gollum.logs import Logs

    return Logs(args.tensorboard, args.wandb)


def network(path: str):  # noqa: ANN202
    """A network from a file or a run directory (its network.npz)."""
    from gollum.network import load

    p = Path(path)
    return load(p / "network.npz" if p.is_dir() else p)


def robot_of(directory: Path) -> str:
    """The robot of a run directory (its ``config.json``), else the default one."""
    from gollum.runs import read_config

    config = directory / "config.json"
    if not config.is_file():
        return DEFAULT_ROBOT
    return registered_id(str(read_config(config)["env_id"]), str(config))


SEED_HELP = "the random seed of the learner, its exploration and the robot's start"


EPISODES_HELP = (
    "episodes to learn; a GOLLUM episode is 30 control steps (1.5 s at 20 Hz) and one "
    "learning update, with no reset in between (a Gymnasium episode runs from a reset to "
    "termination)"
)


class Help(argparse.HelpFormatter):
    """Every option's help ends with its default, where it has one."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        d = action.default
        empty = d is None or d is False or d in ([], "", argparse.SUPPRESS)
        if action.option_strings and not empty and "default" not in text:
            text += " (default: %(default)s)"
        return text


@dataclass(frozen=True)
class Command:
    """A subcommand: its name, its handler (parsed arguments → exit status),
    its one-line help, and the function that adds its arguments (called only
    for the command given, so ``gollum --help`` imports none of them)."""

    name: str
    run: Callable[[argparse.Namespace], int]
    text: str
    arguments: Callable[[argparse.ArgumentParser], None]

    def add(self, sub: Any, with_arguments: bool) -> None:  # noqa: ANN401 - argparse's
        """Register on ``sub`` (argparse's subparsers), with its arguments or not."""
        p = sub.add_parser(self.name, help=self.text, description=self.text, formatter_class=Help)
        p.set_defaults(func=self.run, parser=p)
        if with_arguments:
            self.arguments(p)


def all_methods() -> str:
    """Every method of the registry, comma-separated (the default of --methods)."""
    from gollum.experiments.methods import METHODS

    return ",".join(METHODS)


def condition_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--terrain",
        default="flat",
        help="flat, thin_mat, thick_sponge, rough_paver, inclined_paver or gravel (default: flat)",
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
        "e.g. tau=0.25 (the network's τ), growth.patience=1, tau.sigma=0 (repeatable)",
    )
