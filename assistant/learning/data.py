"""Turning session logs into the learner's inputs: command sequences and stage labels.

Every ``command`` event counts, the refused ones (``ok: false``) included: the paper counts what
the users *said* (its 1052 commands), and a refused command is still the user's habit. Meta
commands (stop, undo, yes/no) are not primitives and are not part of the sequences.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Protocol


class SessionLike(Protocol):
    """The part of ``assistant.sessions.Session`` the learner reads."""

    @property
    def commands(self) -> list[dict]: ...


def session_commands(session: SessionLike) -> list[str]:
    """The primitive codes the user gave, in order."""
    return [str(c["primitive"]) for c in session.commands]


def session_labelled(session: SessionLike) -> tuple[list[str], list[str | None]]:
    """The commands and the stage label of each (None where the log has none)."""
    commands = session.commands
    return [str(c["primitive"]) for c in commands], [c.get("stage") for c in commands]


def sequences_of(sessions: Iterable[SessionLike]) -> list[list[str]]:
    """The command sequence of each session, in the order given."""
    return [session_commands(s) for s in sessions]


def labelled_of(sessions: Iterable[SessionLike]) -> list[tuple[list[str], list[str | None]]]:
    """(commands, stages) of each session, in the order given."""
    return [session_labelled(s) for s in sessions]


def has_labels(labelled: Sequence[tuple[Sequence[str], Sequence[str | None]]]) -> bool:
    """True when at least one command carries a stage label."""
    return any(s is not None for _, stages in labelled for s in stages)
