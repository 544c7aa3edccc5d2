"""The speech stage boundary: audio blocks, utterances, transcripts, what was heard, the protocol.

Audio flows as ``AudioBlock``s from a source (microphone, file, stdin) into the endpointer, which
closes ``Utterance``s (16 kHz mono int16); a ``Recognizer`` turns one into a ``Transcript`` with an
n-best list; ``hear`` picks the best hypothesis that parses and returns ``Heard``, the value the
dialogue consumes and the session log records.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol, runtime_checkable

import numpy as np

from assistant.language.types import ParseResult

SAMPLE_RATE_HZ = 16_000
"""The one rate every recognizer and the endpointer work at."""

Source = Literal["microphone", "file", "stdin"]


@dataclass(frozen=True, slots=True)
class AudioBlock:
    """A short run of audio as it arrives from a source."""

    samples: np.ndarray
    """int16 samples, mono (1-D)."""
    sample_rate_hz: int
    """Samples per second of ``samples``."""
    t_start_s: float
    """Seconds from the start of the stream to the first sample of this block."""
    captured_at: float | None = None
    """``time.monotonic()`` when the block's last sample was captured, for a live source (the
    microphone); None when it is not known (a file read as fast as it decodes)."""

    @property
    def duration_s(self) -> float:
        """Seconds of audio in the block."""
        return len(self.samples) / self.sample_rate_hz


@dataclass(frozen=True, slots=True)
class Utterance:
    """One stretch of speech closed by the endpointer (or a whole push-to-talk press)."""

    samples: np.ndarray
    """int16 mono samples at 16 kHz, including the pre-roll and the closing silence."""
    start_s: float
    """Seconds from the start of the stream to the first sample (pre-roll included)."""
    end_s: float
    """Seconds from the start of the stream to the last sample."""
    source: Source
    """Where the audio came from."""
    path: str | None = None
    """The file it came from (for ``file``), else None; a saved copy may be set by the caller."""
    end_of_speech_at: float = 0.0
    """``time.monotonic()`` when the end of the last speech was captured (live sources; else
    when the endpointer handled it; a push-to-talk press: its release): the latency clock's
    zero, the person's last word."""
    snr_db: float | None = None
    """How far the speech stood above the background, in dB: the loudest tenth of the
    utterance's 30 ms frames over the noise floor of the *input* (before noise suppression).
    None when there was no background to measure (digital silence, or too little audio)."""

    @property
    def duration_s(self) -> float:
        """Seconds of audio in ``samples``."""
        return len(self.samples) / SAMPLE_RATE_HZ


@dataclass(frozen=True, slots=True)
class Hypothesis:
    """One entry of a recognizer's n-best list."""

    text: str
    """Lower-case words, no punctuation; empty when nothing was recognized."""
    confidence: float
    """0..1; comparable within one engine only."""

    def to_dict(self) -> dict[str, Any]:
        return {"text": self.text, "confidence": round(self.confidence, 4)}


@dataclass(frozen=True, slots=True)
class Transcript:
    """What a recognizer made of one utterance."""

    text: str
    """The best hypothesis (``nbest[0].text``), or "" when nothing was recognized."""
    confidence: float
    """0..1 confidence of ``text``; below the engine's threshold the utterance is rejected."""
    nbest: tuple[Hypothesis, ...]
    """Hypotheses best first (at least the best one unless nothing was recognized)."""
    engine: str
    """``pocketsphinx`` or ``vosk`` (with the model name after a colon for vosk)."""
    latency_ms: float
    """Milliseconds from the end of speech (``Utterance.end_of_speech_at``: the closing silence
    included) to this transcript."""
    rtf: float
    """Real-time factor: CPU-seconds of decoding per second of audio."""
    reason: str | None = None
    """Why the recognizer itself rejects the audio (``low_confidence``, ``out_of_grammar``,
    ``no_speech``), or None when it vouches for ``text``."""
    words: tuple[tuple[str, float], ...] = ()
    """Per-word (word, 0..1 posterior) of ``text`` when the engine gives them, else empty."""
    features: np.ndarray | None = field(default=None, compare=False, repr=False)
    """The utterance as the recognizer's acoustic model saw it (Whisper: its encoder frames,
    ``voice.frames_of``), for comparing with the person's own takes; None from other engines."""


@dataclass(frozen=True, slots=True)
class Heard:
    """An utterance, what the recognizer heard, and the parse the dialogue acts on."""

    utterance: Utterance
    transcript: Transcript
    parse: ParseResult
    """Kind ``rejected`` (reason ``low_confidence``/``out_of_grammar``/...) means: never execute."""
    chosen_index: int | None
    """Index in ``transcript.nbest`` of the hypothesis that was parsed, None when rejected."""
    latency_ms: float = 0.0
    """Milliseconds from the end of speech to the parsed command (recognition plus parsing)."""
    audio: str | None = None
    """Path of the saved audio when recording is on (or the replayed file), else None."""
    ask: bool = False
    """The parse is likely but not sure: the dialogue asks "did you say ...?" before acting."""

    @property
    def acted_on(self) -> Hypothesis:
        """The hypothesis the dialogue acts on (a stop may be the second likeliest), else the
        recognizer's text: what a front end shows as heard."""
        if self.chosen_index is not None and self.chosen_index < len(self.transcript.nbest):
            return self.transcript.nbest[self.chosen_index]
        return Hypothesis(self.transcript.text, self.transcript.confidence)

    def to_dict(self) -> dict[str, Any]:
        """The session log's ``utterance`` event fields (assistant/sessions/events.py)."""
        return {
            "source": self.utterance.source,
            "text": self.parse.text,
            "audio": self.audio if self.audio is not None else self.utterance.path,
            "engine": self.transcript.engine,
            "nbest": [h.to_dict() for h in self.transcript.nbest],
            "confidence": round(self.transcript.confidence, 4),
            "latency_ms": round(self.latency_ms, 2),
            "snr_db": None if self.utterance.snr_db is None else round(self.utterance.snr_db, 1),
            "parse": self.parse.to_dict(),
            "ask": self.ask,
        }


@runtime_checkable
class Recognizer(Protocol):
    """A speech recognizer constrained to the grammar's phrases.

    ``transcribe`` decodes a whole utterance. The streaming trio lets a live pipeline decode while
    the user is still speaking, so only the tail is left when the endpointer closes: ``reset``
    starts an utterance, ``accept`` feeds 16 kHz int16 blocks, ``result`` finishes and returns the
    transcript (its latency measured from ``end_of_speech_at``).
    """

    name: str

    def transcribe(self, utterance: Utterance) -> Transcript: ...

    def reset(self) -> None: ...

    def accept(self, block: AudioBlock) -> None: ...

    def result(self, *, end_of_speech_at: float | None = None) -> Transcript: ...

    def set_phrases(self, phrases: Iterable[str]) -> None:
        """Be held to ``phrases`` from the next utterance on (a phrase taught or forgotten)."""
        ...
