"""From an utterance to what the dialogue acts on: recognize, pick the best parsable hypothesis.

The recognizer is constrained to the grammar, so its best hypothesis almost always parses; the
n-best walk matters when a taught phrase or a near-miss sits lower in the list. Nothing is ever
executed on a guess: a transcript the recognizer itself does not vouch for (low confidence, out of
grammar, no speech), or one whose every hypothesis the parser rejects, becomes a rejected
``ParseResult`` with a reason code; the dialogue says "I didn't catch that".
"""

from __future__ import annotations

import logging
import time
from typing import Protocol

from assistant.language.types import ParseResult
from assistant.speech.types import Heard, Recognizer, Transcript, Utterance

_LOGGER = logging.getLogger(__name__)

MIN_HYPOTHESIS_CONFIDENCE = 0.05
"""A lower n-best entry is only tried if its own share of the confidence is at least this."""


class Parser(Protocol):
    """What ``hear`` needs of the command parser."""

    def parse(self, text: str) -> ParseResult: ...


def decide(transcript: Transcript, parser: Parser) -> tuple[ParseResult, int | None]:
    """The parse to act on and the index of the hypothesis it came from (None: rejected)."""
    if transcript.reason is not None or not transcript.nbest:
        reason = transcript.reason or "no_speech"
        return ParseResult(text=transcript.text, kind="rejected", reason=reason), None
    first: ParseResult | None = None
    for i, hyp in enumerate(transcript.nbest):
        if i > 0 and hyp.confidence < MIN_HYPOTHESIS_CONFIDENCE:
            break
        parse = parser.parse(hyp.text)
        first = first or parse
        if parse.kind != "rejected":
            return parse, i
    assert first is not None
    reason = "out_of_grammar" if first.reason in (None, "no_match") else first.reason
    return (
        ParseResult(
            text=transcript.text,
            kind="rejected",
            suggestions=first.suggestions,
            confidence=first.confidence,
            reason=reason,
        ),
        None,
    )


def hear(utterance: Utterance, recognizer: Recognizer, parser: Parser) -> Heard:
    """Recognize ``utterance`` and parse the best hypothesis that parses.

    Args:
        utterance: 16 kHz mono int16 audio closed by the endpointer.
        recognizer: any ``Recognizer``.
        parser: the command parser (``CommandParser``), with the user's phrasebook.

    Returns:
        ``Heard`` whose ``parse.kind`` is ``rejected`` (reason ``low_confidence``,
        ``out_of_grammar``, ``no_speech``...) whenever nothing should be executed, and whose
        ``latency_ms`` runs from ``utterance.end_of_speech_at`` to the parsed command.
    """
    transcript = recognizer.transcribe(utterance)
    return heard_from(utterance, transcript, parser)


def heard_from(utterance: Utterance, transcript: Transcript, parser: Parser) -> Heard:
    """``hear`` for a transcript already made (the streaming path)."""
    parse, index = decide(transcript, parser)
    latency = (
        (time.monotonic() - utterance.end_of_speech_at) * 1e3 if utterance.end_of_speech_at else 0.0
    )
    _LOGGER.debug(
        "heard %r conf=%.2f -> %s (%s) in %.1f ms",
        transcript.text,
        transcript.confidence,
        parse.kind,
        parse.reason,
        latency,
    )
    return Heard(utterance, transcript, parse, index, latency_ms=latency)
