"""The ``grasp-assistant`` command line: one sub-command per job, each defined beside its code.

Each sub-command module exposes ``register(subparsers)``, which adds its parser and sets
``func`` (``args -> int`` exit code) as a default. Modules import their heavy dependencies
(PyBullet, PocketSphinx, scikit-learn) inside ``func``, so ``--help`` and the typed prompt start
fast. This is the one place, with ``__main__``, that turns an ``AssistantError`` into a one-line
message and an exit code instead of a traceback (STYLE.md, convention 17).
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys
from collections.abc import Sequence

from assistant import __version__
from assistant.errors import AssistantError

_LOGGER = logging.getLogger(__name__)

SUBCOMMAND_MODULES: tuple[str, ...] = (
    "assistant.tui.cli",  # run
    "assistant.language.cli",  # parse
    "assistant.tui.replay",  # replay
    "assistant.speech.cli",  # devices, models
    "assistant.study.cli",  # corpus, experiment
    "assistant.learning.cli",  # learn
    "assistant.study.experiments.cli",  # experiment
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="grasp-assistant",
        description="Teach a simulated CRS A255 arm to grasp small objects by speaking to it.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    parser.add_argument(
        "-v", "--verbose", action="count", default=0, help="log more (-v info, -vv debug)"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def _configure_logging(verbosity: int) -> None:
    level = logging.WARNING if verbosity <= 0 else logging.INFO if verbosity == 1 else logging.DEBUG
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        args = parser.parse_args([*argv, "run"])  # no command: start a session
    _configure_logging(args.verbose)
    func = args.func
    try:
        return int(func(args) or 0)
    except AssistantError as e:
        print(f"grasp-assistant: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("grasp-assistant: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except OSError as e:  # a folder given that cannot be written, a full disk...
        where = f" {str(e.filename)!r}" if e.filename else ""
        print(f"grasp-assistant: can't use{where}: {e.strerror or e}", file=sys.stderr)
        return 1
