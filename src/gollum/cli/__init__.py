"""The ``gollum`` command. Thin: each subcommand parses and calls one
library function; the commands live by kind in this package's modules
(``runs``, ``methods``, ``robot``, ``networks``, ``demonstration``), each
one's arguments beside its handler, and ``common`` holds what they share."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from gollum.cli import demonstration, methods, networks, robot, runs

COMMANDS = tuple(
    c for module in (runs, methods, networks, demonstration, robot) for c in module.COMMANDS
)
"""Every command, in the order ``gollum --help`` lists them."""


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser; of the subcommands, only those ``argv``
    (default: ``sys.argv``) names get their arguments, so each command's
    imports are its own and ``gollum --help`` and ``--version`` start fast."""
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
    given = set(sys.argv[1:] if argv is None else argv)
    for command in COMMANDS:
        command.add(sub, with_arguments=command.name in given)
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
    args = build_parser(argv).parse_args(argv)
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
