"""How a simulated user puts a command into words: the grammar's phrasings, with personal taste.

Every user has a favourite phrasing per primitive and per magnitude descriptor (drawn once), uses
it most of the time and another of the grammar's phrasings otherwise. Only phrasings from the
grammar are used, and each phrase is checked to parse back to exactly the intended command with
the real parser, so a corpus session replays through the same parser (or, rendered to speech,
through the recognizer constrained to the grammar's phrase list).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

import numpy as np

from assistant.errors import GrammarError
from assistant.language.types import GRIPPER, PRIMITIVES, Command, Magnitude, ParseKind
from assistant.study.users.habits import MAGNITUDES, Habits

_LOGGER = logging.getLogger(__name__)


@dataclass(frozen=True, slots=True)
class Utterance:
    """One thing a simulated user says: the words, what they mean, and the stage it belongs to."""

    phrase: str
    command: Command
    """The command the phrase parses to (as the parser returns it)."""
    stage: str
    """R, T, G or M: the policy's phase when it chose the command."""


class Voice:
    """Phrases commands from a grammar and checks them against a parser.

    Args:
        grammar: a ``Grammar`` (``primitive_phrases``, ``magnitude_phrases``, ``canonical`` and,
            when it has it, ``phrases`` — the complete utterances the recognizers accept).
        parser: a ``CommandParser``; every phrase said must parse to exactly its command.
    """

    def __init__(self, grammar: Any, parser: Any) -> None:
        self._grammar = grammar
        self._parser = parser
        self._primitive = {code: list(grammar.primitive_phrases(code)) for code in PRIMITIVES}
        self._magnitude = {m: [p for p in grammar.magnitude_phrases(m) if p] for m in MAGNITUDES}
        known = getattr(grammar, "phrases", None)
        self._known: set[str] | None = set(known()) if callable(known) else None
        self._checked: dict[tuple[str, str, str], Command | None] = {}
        for code, phrases in self._primitive.items():
            if not phrases:
                raise GrammarError(f"the grammar has no phrasing for primitive {code!r}")

    def say(
        self,
        code: str,
        magnitude: Magnitude,
        habits: Habits,
        rng: np.random.Generator,
        *,
        stage: str,
    ) -> Utterance:
        """Words for ``code`` with ``magnitude`` in this user's style, verified by the parser.

        Raises:
            GrammarError: not even the grammar's canonical phrase parses back to the command
                (a broken grammar; the corpus must not record a phrase that means something else).
        """
        if code in GRIPPER:
            magnitude = Magnitude.DEFAULT
        for phrase in self._candidates(code, magnitude, habits, rng):
            command = self._check(phrase, code, magnitude)
            if command is not None:
                return Utterance(phrase=phrase, command=command, stage=stage)
        canonical = self._grammar.canonical(code, magnitude)
        command = self._check(canonical, code, magnitude, require_known=False)
        if command is None:
            raise GrammarError(
                f"the canonical phrase {canonical!r} does not parse back to {code} {magnitude}"
            )
        return Utterance(phrase=canonical, command=command, stage=stage)

    def _candidates(
        self, code: str, magnitude: Magnitude, habits: Habits, rng: np.random.Generator
    ) -> list[str]:
        """The phrasings to try, the user's pick first, then the rest in a seeded order."""
        verbs = self._primitive[code]
        words = self._magnitude[magnitude] if code not in GRIPPER else []
        verb = self._pick(verbs, habits.favourite_phrase[code], habits.phrase_loyalty, rng)
        if magnitude == Magnitude.DEFAULT or code in GRIPPER or not words:
            first = [verb]
            rest = [v for v in verbs if v != verb]
            return first + [rest[i] for i in rng.permutation(len(rest))]
        word = self._pick(
            words, habits.favourite_magnitude_phrase[magnitude.value], habits.phrase_loyalty, rng
        )
        first = [f"{verb} {word}"]
        others = [f"{v} {w}" for v in verbs for w in words if (v, w) != (verb, word)]
        return first + [others[i] for i in rng.permutation(len(others))][:12]

    @staticmethod
    def _pick(options: list[str], favourite: int, loyalty: float, rng: np.random.Generator) -> str:
        if rng.random() < loyalty:
            return options[favourite % len(options)]
        return options[int(rng.integers(0, len(options)))]

    def _check(
        self, phrase: str, code: str, magnitude: Magnitude, *, require_known: bool = True
    ) -> Command | None:
        key = (phrase, code, magnitude.value)
        if key not in self._checked:
            ok = None
            if not require_known or self._known is None or phrase in self._known:
                result = self._parser.parse(phrase)
                if (
                    result.kind is ParseKind.COMMAND
                    and len(result.commands) == 1
                    and result.commands[0].primitive == code
                    and result.commands[0].magnitude == magnitude
                ):
                    ok = result.commands[0]
            if ok is None:
                _LOGGER.debug("phrase %r does not say %s %s; not used", phrase, code, magnitude)
            self._checked[key] = ok
        return self._checked[key]
