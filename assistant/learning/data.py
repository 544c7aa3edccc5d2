"""Turning session logs into the learner's inputs: command sequences and stage labels.

Every ``command`` event counts, the refused ones (``ok: false``) included: the paper counts what
the users *said* (its 1052 commands), and a refused command is still the user's habit. Meta
commands (stop, undo, yes/no) are not primitives and are not part of the sequences.

Stage labels: a simulated session logs the stage each command was given in (``command.stage``).
A person's session has none; it logs instead the stage the live engine recognised after each
command (the ``intent`` event of the same ``index``), which is used in its place. A session with
neither (run with ``--learner off``) can have its stages inferred by a fitted classifier
(``infer_stages``), the same windows the live engine would have classified.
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
    """The commands and the stage label of each: the logged one, else the stage the live engine
    recognised after it, else None."""
    commands = session.commands
    engine = engine_stages(session)
    return [str(c["primitive"]) for c in commands], [
        c.get("stage") or engine.get(c.get("index")) for c in commands
    ]


def engine_stages(session: SessionLike) -> dict[int, str]:
    """Command index → the stage the live engine recognised after it (``intent`` events)."""
    of_type = getattr(session, "of_type", None)
    if of_type is None:
        return {}
    return {
        e["index"]: str(e["stage"])
        for e in of_type("intent")
        if isinstance(e.get("index"), int) and e.get("stage")
    }


class StageLabeller(Protocol):
    def classify(self, window: Sequence[str]) -> tuple[str, float]: ...


def infer_stages(
    labelled: Sequence[tuple[list[str], list[str | None]]], classifier: StageLabeller, window: int
) -> list[tuple[list[str], list[str | None]]]:
    """Fill each missing label with the stage ``classifier`` gives the ``window`` commands ending
    at that command (None for the first ``window - 1``, as the live engine)."""
    out: list[tuple[list[str], list[str | None]]] = []
    for commands, stages in labelled:
        filled = [
            stage
            if stage is not None
            else (
                classifier.classify(commands[i + 1 - window : i + 1])[0]
                if i + 1 >= window
                else None
            )
            for i, stage in enumerate(stages)
        ]
        out.append((commands, filled))
    return out


def sequences_of(sessions: Iterable[SessionLike]) -> list[list[str]]:
    """The command sequence of each session, in the order given."""
    return [session_commands(s) for s in sessions]


def labelled_of(sessions: Iterable[SessionLike]) -> list[tuple[list[str], list[str | None]]]:
    """(commands, stages) of each session, in the order given."""
    return [session_labelled(s) for s in sessions]


def has_labels(labelled: Sequence[tuple[Sequence[str], Sequence[str | None]]]) -> bool:
    """True when at least one command carries a stage label."""
    return any(s is not None for _, stages in labelled for s in stages)
