"""The ``prosthesis-grasp`` command.

Each sub-package that offers commands has a ``cli.py`` with ``register(subparsers)``, which adds
its sub-command and sets ``handler`` (a function of the parsed arguments returning an exit code).
Handlers import their heavy dependencies themselves, so ``prosthesis-grasp --help`` stays fast.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from prosthesis_grasp.errors import ProsthesisGraspError

__all__ = ["build_parser", "main"]

#: Modules whose ``register(subparsers)`` adds a sub-command, in the order ``--help`` lists them.
COMMAND_MODULES = (
    "prosthesis_grasp.demo",
    "prosthesis_grasp.hands.cli",
    "prosthesis_grasp.objects.cli",
    "prosthesis_grasp.trajectories.cli",
    "prosthesis_grasp.emg.cli",
    "prosthesis_grasp.training.cli",
    "prosthesis_grasp.datasets.cli",
    "prosthesis_grasp.hardware.cli",
)


def build_parser() -> argparse.ArgumentParser:
    """Return the parser with every sub-command registered."""
    parser = argparse.ArgumentParser(
        prog="prosthesis-grasp",
        description="Semi-autonomous prosthetic grasping: simulation, training, real hand.",
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module_name in COMMAND_MODULES:
        importlib.import_module(module_name).register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code (2 for a library error, with its message)."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.handler(args) or 0)
    except ProsthesisGraspError as exc:
        print(f"prosthesis-grasp: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
