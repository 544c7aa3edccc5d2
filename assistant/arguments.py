"""The argparse types the sub-commands share: a mistake in an option is a usage message (exit
2) naming the option, never a traceback from deep inside the program."""

from __future__ import annotations

import argparse

from assistant.paths import user_slug


def user_name(text: str) -> str:
    """``--user``: a name that can be a folder."""
    try:
        user_slug(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return text


def seed(text: str) -> int:
    """``--seed``: a whole number, 0 or more (numpy's generators take no negative seed)."""
    return _whole(text, 0, "a seed is a whole number, 0 or more")


def positive(text: str) -> int:
    """A count of 1 or more (``--jobs``)."""
    return _whole(text, 1, "expected a whole number, 1 or more")


def _whole(text: str, least: int, wanted: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{wanted}, actually: {text!r}") from None
    if value < least:
        raise argparse.ArgumentTypeError(f"{wanted}, actually: {value}")
    return value
