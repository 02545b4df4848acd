"""A trained network on its own: explain (behaviour model), merge, retime.

Each command's arguments sit right above its handler; the handler parses
and calls one library function (docs/developer.md).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from gollum.cli import common


def _observation_names(target: Path, n: int) -> tuple[str, ...] | None:
    """The names of the ``n`` inputs the network reads: its run's env's
    observation parts (``observation_structure``; the default robot for a
    bare network file), with or without the command inputs; None if neither fits."""
    from gollum.envs import feedback_names, make_env
    from gollum.envs.contract import optional

    for commands in (False, True):
        try:
            env = make_env(common.robot_of(target), commands=commands)
        except ValueError:  # a robot without command inputs
            continue
        names = feedback_names(optional(env, "observation_structure", {}), n)
        env.close()
        if names:
            return names
    return None


def _explain_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("target", help="network .npz or run directory")
    p.add_argument("--out", help="output directory (default: <run>/explain)")


def _explain(args: argparse.Namespace) -> int:
    from gollum.demonstration.run import SUMMARY
    from gollum.interpret.behavior_model import explain

    net = common.network(args.target)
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


def _merge_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("base", help="network .npz or run directory to add skills to")
    p.add_argument("other", help="network .npz or run directory giving the skills")
    p.add_argument("--skills", help="comma-separated skills of OTHER (default: all)")
    p.add_argument("--out", required=True, help="merged network .npz")


def _merge(args: argparse.Namespace) -> int:
    from gollum.interpret.modify import merge
    from gollum.network import save

    skills = [int(s) for s in args.skills.split(",")] if args.skills else None
    merged = merge(common.network(args.base), common.network(args.other), skills)
    print(f"merged network ({merged.n_subnetworks} skills): {save(merged, args.out)}")
    return 0


def _retime_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("target", help="network .npz or run directory")
    p.add_argument("--tau", type=float, required=True, help="the new τ, in (0, 1)")
    p.add_argument("--skill", type=int, help="retime only this skill (default: every skill)")
    p.add_argument("--out", required=True, help="retimed network .npz")


def _retime(args: argparse.Namespace) -> int:
    from gollum.interpret.modify import retime
    from gollum.network import save

    path = save(retime(common.network(args.target), args.tau, args.skill), args.out)
    which = "every skill" if args.skill is None else f"skill {args.skill}"
    print(f"retimed network ({which} at tau={args.tau}): {path}")
    return 0


COMMANDS = (
    common.Command(
        "explain",
        _explain,
        "behaviour model (JSON, DOT, figure) of a network or run",
        _explain_arguments,
    ),
    common.Command(
        "merge", _merge, "add skills of another trained network, without training", _merge_arguments
    ),
    common.Command(
        "retime", _retime, "change the walking frequency (tau) of a network", _retime_arguments
    ),
)
"""This module's commands, in the order ``gollum --help`` lists them."""
