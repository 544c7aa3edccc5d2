"""``grasp-assistant parse [--json] [--user NAME] TEXT...``: show how the parser reads each text.

Rejections are answers, not failures: the exit code is 0 whenever the texts could be read, and 2
only for a usage error (no text, a bad user name).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path
from typing import Any

from assistant.arguments import user_name
from assistant.language.types import ParseKind

_LOGGER = logging.getLogger(__name__)


def register(subparsers: Any) -> None:
    """Add the ``parse`` sub-command."""
    parser = subparsers.add_parser(
        "parse",
        help="show how typed or recognized text is read as commands",
        description="Parse each TEXT as the assistant would and print the result.",
    )
    parser.add_argument("texts", nargs="+", metavar="TEXT", help="an utterance (quote it)")
    parser.add_argument("--json", action="store_true", help="one JSON object per line")
    parser.add_argument(
        "--user", type=user_name, metavar="NAME", help="apply this user's taught phrases"
    )
    parser.add_argument(
        "--users-dir", type=Path, default=None, help="where users' phrase books live"
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Parse and print every text; 0 when done."""
    from assistant.language.parser import CommandParser
    from assistant.language.phrasebook import PhraseBook

    phrasebook = None if args.user is None else PhraseBook.load(args.user, args.users_dir)
    parser = CommandParser(phrasebook=phrasebook)
    out = sys.stdout
    for text in args.texts:
        result = parser.parse(_argv_text(text))
        if args.json:
            out.write(json.dumps(result.to_dict(), ensure_ascii=False) + "\n")
        else:
            out.write(describe(result, parser) + "\n")
    out.flush()
    return 0


def _argv_text(text: str) -> str | bytes:
    """Command-line text as given; undecodable bytes (surrogate escapes) go back to bytes."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return text.encode("utf-8", errors="surrogateescape")
    return text


def describe(result: Any, parser: Any) -> str:
    """One readable line for a ``ParseResult``.

    >>> from assistant.language.parser import CommandParser
    >>> p = CommandParser()
    >>> describe(p.parse("move down a little and left"), p)
    "'move down a little and left' → move down a little; move left  (confidence 1.00)"
    """
    shown = result.text if len(result.text) <= 60 else result.text[:57] + "..."
    if result.kind is ParseKind.COMMAND:
        said = "; ".join(parser.grammar.describe(c) for c in result.commands)
        return f"{shown!r} → {said}  (confidence {result.confidence:.2f})"
    if result.kind is ParseKind.META:
        extra = ""
        if result.meta.argument:
            extra = " " + ", ".join(f"{k}={v!r}" for k, v in result.meta.argument.items())
        return f"{shown!r} → {result.meta.name}{extra}  (confidence {result.confidence:.2f})"
    line = f"{shown!r} → rejected ({result.reason})"
    if result.suggestions:
        line += "; closest: " + ", ".join(repr(s) for s in result.suggestions)
    return line
