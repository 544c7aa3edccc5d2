"""A second ear for "stop", for an engine that cannot hear it in people's voices.

PocketSphinx hears real people's "stop" about one time in ten, and its confidence is 1 or 0,
so the stop rule (``hear.decide``) has nothing to weigh. Whisper weighs every phrasing of stop
on every utterance (``whisper.py``); ``StopCheck`` asks it that one question about each
utterance another engine heard: how much of its probability do the phrasings of stop hold,
against everything else it could have heard (its own free decode)? The two are then mixed:

    P(stop) = s + (1 - s) * P_engine(stop),   P(anything else) = (1 - s) * P_engine(it)

where ``s`` is Whisper's share on stop. Whisper judges "stop or not", the engine what else it
was; the stop rule then acts on the mixture as on any transcript (the engine's text and its
reason for a refusal stay: they are what is shown when it is no stop). Whisper hears the audio as it
was spoken (not RNNoise's output, which it hears worse).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable

from assistant.speech.types import Hypothesis, Recognizer, Transcript, Utterance


class StopCheck:
    """Mix a stop detector's verdict into another engine's transcripts.

    Args:
        ear: a recognizer held to the phrasings of stop only (a ``WhisperRecognizer`` built on
            ``stop_phrases()``): each of its hypotheses is a phrasing of stop except what else
            it heard.
        stop_texts: the phrasings of stop.
    """

    def __init__(self, ear: Recognizer, stop_texts: Iterable[str]):
        self.ear = ear
        self._stops = frozenset(stop_texts)

    def share(self, utterance: Utterance) -> tuple[float, tuple[Hypothesis, ...]]:
        """The ear's probability that ``utterance`` is a stop, and its stop hypotheses."""
        heard = self.ear.transcribe(utterance)
        stops = tuple(h for h in heard.nbest if h.text in self._stops)
        return sum(h.confidence for h in stops), stops

    def checked(self, utterance: Utterance, transcript: Transcript) -> Transcript:
        """``transcript`` with the ear's stop hypotheses mixed in (module docstring)."""
        s, stops = self.share(utterance)
        if s <= 0.0:
            return transcript
        by_text = {h.text: (1.0 - s) * h.confidence for h in transcript.nbest}
        for h in stops:
            by_text[h.text] = by_text.get(h.text, 0.0) + h.confidence
        nbest = tuple(
            Hypothesis(text, c) for text, c in sorted(by_text.items(), key=lambda kv: -kv[1])
        )
        return dataclasses.replace(transcript, confidence=(1.0 - s) * transcript.confidence,
                                   nbest=nbest)  # fmt: skip
