"""Suggestions from a partial reading: the commands that fit the words that were understood.

When the whole utterance did not make a command ("rotate a bit"), the parser offers first the
commands its understood pieces could belong to ("rotate left a little", "rotate right a
little"...), then the closest phrases. This module holds that guess (``partial_suggestions``);
``CommandParser._partial`` calls it.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, replace

from assistant.language.clauses import Rejected, fold_amounts
from assistant.language.grammar import VERB_CLASSES, Grammar
from assistant.language.lexer import Item
from assistant.language.types import (
    MAGNITUDE_FACTORS,
    ROTATIONS,
    TRANSLATIONS,
    Command,
    Magnitude,
)


@dataclass(frozen=True, slots=True)
class _Understood:
    """The pieces of a command the words named, whatever else failed."""

    verbs: set[object]
    """Verb classes, said ("rotate") or implied ("lower": move)."""
    dirs: set[object]
    """Directions, said or implied."""
    grips: list[str]
    """Gripper codes (O, C), in the order said."""
    mags: list[Magnitude]
    """Magnitude words, in the order said; the first one is offered."""
    amounts: list[object]
    """Explicit amounts and bare units, each ``("length"|"angle", size)``; the first is offered."""

    @property
    def anything(self) -> bool:
        """Whether any piece of a command was understood at all."""
        return bool(self.verbs or self.dirs or self.grips or self.mags or self.amounts)


def partial_suggestions(content: list[Item], grammar: Grammar) -> list[str]:
    """Commands that fit the understood ``content`` items, described in the grammar's words.

    Gripper words come first, then every primitive of the verb classes said (or guessed) in the
    directions said (or all of them), each with the first magnitude or fitting amount said.
    """
    understood = _understood(content)
    if not understood.anything:
        return []
    codes = [*understood.grips, *_motion_codes(understood, grammar)]
    return [
        grammar.describe(_suggestion(code, understood, grammar)) for code in dict.fromkeys(codes)
    ]


def _understood(content: list[Item]) -> _Understood:
    """Collect the command pieces of ``content``, its numbers and units folded when they fold (a
    refused amount still says which kind of move was meant)."""
    with contextlib.suppress(Rejected):
        content = fold_amounts(content)
    verbs = {i.value for i in content if i.kind == "verb"}
    verbs |= {i.value[0] for i in content if i.kind == "implied"}  # type: ignore[index]
    dirs = {i.value for i in content if i.kind == "dir"}
    dirs |= {i.value[1] for i in content if i.kind == "implied"}  # type: ignore[index]
    return _Understood(
        verbs=verbs,
        dirs=dirs,
        grips=[str(i.value) for i in content if i.kind == "grip"],
        mags=[Magnitude(i.value) for i in content if i.kind == "mag"],
        amounts=[i.value for i in content if i.kind in {"amount", "unit"}],
    )


def _motion_codes(understood: _Understood, grammar: Grammar) -> list[str]:
    """The primitives of the verb classes said (else guessed) toward the directions said (any
    direction when none was said)."""
    classes = [v for v in VERB_CLASSES if v in understood.verbs] or _guessed_classes(understood)
    return [
        code
        for verb in classes
        for direction, code in grammar.resolve[verb].items()
        if not understood.dirs or direction in understood.dirs
    ]


def _guessed_classes(understood: _Understood) -> list[str]:
    """Verb classes to offer when no verb was said: a direction is moved toward; an angle is
    turned or tilted; anything else may be a move or a turn."""
    angles = any(a[0] == "angle" for a in understood.amounts)  # type: ignore[index]
    if understood.dirs:
        return ["move"]
    return ["rotate", "tilt"] if angles else ["move", "rotate"]


def _suggestion(code: str, understood: _Understood, grammar: Grammar) -> Command:
    """The command ``code`` with the first magnitude said, or with the first amount said when it
    fits ``code`` (a distance on a translation, an angle on a rotation) and the caps."""
    mag = understood.mags[0] if understood.mags else Magnitude.DEFAULT
    command = Command(code, mag)
    if understood.mags:
        command = replace(command, factor=MAGNITUDE_FACTORS[mag])
    if not understood.amounts:
        return command
    kind, size = understood.amounts[0]  # type: ignore[misc]
    cap = grammar.max_distance_m if kind == "length" else grammar.max_angle_deg
    if not 0 < size <= cap:
        return command  # never suggest the amount that was refused
    if kind == "length" and code in TRANSLATIONS:
        return Command(code, Magnitude.EXPLICIT, None, distance_m=size)
    if kind == "angle" and code in ROTATIONS:
        return Command(code, Magnitude.EXPLICIT, None, angle_deg=size)
    return command
