"""From a transcript to what the dialogue acts on: the stop rule, then execute, ask or refuse.

The recognizer gives each hypothesis a confidence (Whisper: its own posterior over the grammar's
nearest phrases, every phrase of "stop" and whatever else it heard). The costs of the outcomes
are asymmetric, and the decision follows from them, not from a threshold fitted to recordings:

- a needless halt costs little and is always safe, a motion where a halt was asked is the worst
  outcome: so when the hypotheses that mean "stop" hold ``STOP_SHARE`` of the probability (one
  chance in ten), the utterance is a stop, whatever else was likelier;
- a wrong motion costs about ten questions: a command is executed when its meaning holds
  ``EXECUTE_CONFIDENCE``; from ``ASK_CONFIDENCE`` (likelier right than wrong) the assistant asks
  "Did you say 'move left'?" and waits for yes or no; below, "I didn't catch that".

A meaning's confidence is the sum over the hypotheses that parse to it ("go down" and "move
down" are one command). Nothing is ever executed on a guess.
"""

from __future__ import annotations

import logging
import time
from typing import Protocol

from assistant.language.types import MetaName, ParseKind, ParseResult
from assistant.speech.types import Heard, Transcript, Utterance
from assistant.speech.voice import VoiceMatch, VoiceMemory

_LOGGER = logging.getLogger(__name__)

STOP_SHARE = 0.1
"""Share of the probability held by "stop" hypotheses from which an utterance is a stop."""
EXECUTE_CONFIDENCE = 0.9
"""Confidence of a meaning from which it is executed without asking."""
ASK_CONFIDENCE = 0.5
"""Confidence of a meaning from which the assistant asks "did you say ...?"."""
MIN_HYPOTHESIS_CONFIDENCE = 0.01
"""Hypotheses less likely than this are not parsed (they cannot change the decision)."""


class Parser(Protocol):
    """What ``decide`` needs of the command parser."""

    def parse(self, text: str) -> ParseResult: ...


def meaning(parse: ParseResult) -> tuple | None:
    """What a parse asks for: kind, (primitive, magnitude) pairs, meta name; None if rejected."""
    if parse.kind is ParseKind.REJECTED:
        return None
    return (
        parse.kind,
        tuple((c.primitive, c.magnitude.value) for c in parse.commands),
        parse.meta.name if parse.meta else None,
    )


Decision = tuple[ParseResult, int | None, bool]
"""The parse to act on, the index of its hypothesis (None: refused or not among them), and
whether to ask first."""


def decide(transcript: Transcript, parser: Parser, voice: VoiceMemory | None = None) -> Decision:
    """What to act on: Whisper's confidences by the rules above, then the person's own takes
    (``voice``), if any, weighed by ``with_voice``."""
    decision = by_confidence(transcript, parser)
    if voice is None or transcript.features is None or decision[0].is_stop:
        return decision
    return with_voice(decision, voice.match(transcript.features), transcript, parser)


def with_voice(
    decision: Decision, match: VoiceMatch | None, transcript: Transcript, parser: Parser
) -> Decision:
    """The decision, one step up or down the ladder where the person's takes say so.

    Never from or to a stop, never to a motion on the takes alone:

    - Whisper asks about X and the takes agree it is X: two ears agree, X is done at once;
    - the takes are close to X and Whisper heard something else, command or nothing: the
      assistant asks "Did you say X?" (a question is safe; a yes is a new take);
    - otherwise Whisper's decision stands (a meta command it is sure of too: a "yes" to a
      question is not overruled by a take of a command).
    """
    parse, index, ask = decision
    if match is None or parse.is_stop or (parse.kind is ParseKind.META and not ask):
        return decision
    said = parser.parse(match.phrase)
    if said.kind is not ParseKind.COMMAND or said.is_stop:
        return decision
    if meaning(said) == meaning(parse):
        return (parse, index, False) if ask and match.agrees else decision
    if not match.close:
        return decision
    found = [i for i, h in enumerate(transcript.nbest) if h.text == match.phrase]
    return said, (found[0] if found else None), True


def by_confidence(transcript: Transcript, parser: Parser) -> Decision:
    """The parse to act on, the index of its hypothesis (None: refused), and whether to ask.

    >>> from assistant.language.parser import CommandParser
    >>> from assistant.speech.types import Hypothesis
    >>> t = Transcript("move left", 0.8, (Hypothesis("move left", 0.8), Hypothesis("stop", 0.2)),
    ...                "test", 0.0, 0.0)
    >>> parse, index, ask = by_confidence(t, CommandParser())
    >>> parse.is_stop, index, ask
    (True, 1, False)
    """
    if not transcript.nbest:
        reason = transcript.reason or "no_speech"
        return (
            ParseResult(text=transcript.text, kind=ParseKind.REJECTED, reason=reason),
            None,
            False,
        )
    parses: list[tuple[int, ParseResult, float]] = []
    for i, hyp in enumerate(transcript.nbest):
        if i > 0 and hyp.confidence < MIN_HYPOTHESIS_CONFIDENCE:
            break
        parses.append((i, parser.parse(hyp.text), hyp.confidence))
    stops = [(i, p, c) for i, p, c in parses if p.is_stop]
    if stops and sum(c for _, _, c in stops) >= STOP_SHARE:
        i, parse, _ = stops[0]
        return parse, i, False
    first = parses[0][1]
    if transcript.reason is not None:
        return _refused(transcript, first, transcript.reason), None, False
    by_meaning: dict[tuple, float] = {}
    for _, p, c in parses:
        key = meaning(p)
        if key is not None:
            by_meaning[key] = by_meaning.get(key, 0.0) + c
    for i, parse, _ in parses:
        key = meaning(parse)
        if key is None:
            continue
        confidence = by_meaning[key]
        if confidence >= EXECUTE_CONFIDENCE:
            return parse, i, False
        confirmable = not (
            parse.kind is ParseKind.META
            and parse.meta
            and parse.meta.name in (MetaName.YES, MetaName.NO)
        )
        if confidence >= ASK_CONFIDENCE and confirmable:
            return parse, i, True
        return _refused(transcript, parse, "low_confidence"), None, False
    reason = "out_of_grammar" if first.reason in (None, "no_match") else first.reason
    return _refused(transcript, first, reason), None, False


def _refused(transcript: Transcript, parse: ParseResult, reason: str) -> ParseResult:
    return ParseResult(
        text=transcript.text,
        kind=ParseKind.REJECTED,
        suggestions=parse.suggestions,
        confidence=parse.confidence,
        reason=reason,
    )


def heard_from(
    utterance: Utterance,
    transcript: Transcript,
    parser: Parser,
    voice: VoiceMemory | None = None,
) -> Heard:
    """What the dialogue acts on, from an utterance and its transcript (and the person's takes)."""
    parse, index, ask = decide(transcript, parser, voice)
    latency = (
        (time.monotonic() - utterance.end_of_speech_at) * 1e3 if utterance.end_of_speech_at else 0.0
    )
    _LOGGER.debug(
        "heard %r conf=%.2f -> %s (%s%s) in %.1f ms",
        transcript.text,
        transcript.confidence,
        parse.kind,
        parse.reason,
        ", ask" if ask else "",
        latency,
    )
    return Heard(utterance, transcript, parse, index, latency_ms=latency, ask=ask)
