"""The ``gollum`` command. Thin: each subcommand parses and calls one
library function; the commands live by kind in this package's modules
(``runs``, ``methods``, ``robot``, ``networks``, ``demonstration``), each
one's arguments beside its handler, and ``common`` holds what they share."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from gollum.cli import demonstration, methods, networks, robot, runs

COMMANDS = (runs, methods, networks, demonstration, robot)
"""The modules of commands, in the order ``gollum --help`` lists them."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    from gollum.version import __version__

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
    parser.add_argument("--version", action="version", version=f"gollum {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for module in COMMANDS:
        module.add(sub)
    return parser


EXTRAS = {
    "baselines": ("torch", "stable_baselines3"),
    "tensorboard": ("tensorboard", "tensorboardX"),
    "ray": ("ray",),
    "wandb": ("wandb",),
    "stats": ("rliable", "arch", "pandas"),
}
"""The optional dependencies (pyproject.toml's extras) by the modules they bring."""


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
