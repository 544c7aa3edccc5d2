"""Two recognizers in turn: the second is asked only when the first finds no phrase.

PocketSphinx is fast and rejects well, but in loud noise and babble it rejects most commands
(docs/speech.md, "What limits accuracy in noise"). Whisper hears more of them, at a few times
the CPU. So ``pocketsphinx+whisper`` keeps PocketSphinx's answer whenever it has one, and only an
utterance it rejects as out of grammar gets a second hearing. A quiet room costs what
PocketSphinx costs; what PocketSphinx accepted is never second-guessed.

The first recognizer can also hand the second a phrase to weigh (``proposer``: PocketSphinx's
decode without its garbage loop, ``PocketSphinxRecognizer.forced_phrase``). Two recognizers that
hear the audio independently and agree are better evidence than either alone: Whisper accepts
its own best phrase on looser terms when it means what the proposal means (``whisper.py``).
Measured: more commands heard in noise, no more false accepts (docs/speech.md).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import numpy as np

from assistant.speech.types import SAMPLE_RATE_HZ, AudioBlock, Recognizer, Transcript, Utterance

SECOND_HEARING = ("out_of_grammar",)
"""The first recognizer's rejections the second is asked about (silence, ``no_speech``, is not)."""


class FallbackRecognizer:
    """``first``'s transcript, or ``second``'s when ``first`` rejects the audio as no phrase.

    The latency runs from the end of speech to the transcript returned, both decodes included;
    the RTF is the CPU of both (the second's only when it was asked) over the audio heard.
    """

    def __init__(
        self,
        first: Recognizer,
        second: Recognizer,
        *,
        proposer: Callable[[np.ndarray], str | None] | None = None,
    ):
        self.first, self.second = first, second
        self.proposer = proposer
        """The audio's phrase by another route, passed to ``second`` as ``proposal=`` (which it
        must then accept); None: ``second`` is asked with no proposal."""
        self.name = f"{first.name}+{second.name.split(':')[0]}"
        self.asked = 0
        """How many utterances the second recognizer was asked about."""
        self._blocks: list[AudioBlock] = []
        self._cpu_s = 0.0
        self._audio_s = 0.0

    def transcribe(self, utterance: Utterance) -> Transcript:
        t0 = time.process_time()
        out = self.first.transcribe(utterance)
        if out.reason in SECOND_HEARING:
            self.asked += 1
            out = self.second.transcribe(utterance, **self._proposal(utterance.samples))
        return self._done(out, t0, utterance.duration_s)

    def reset(self) -> None:
        self.first.reset()
        self._blocks = []

    def accept(self, block: AudioBlock) -> None:
        t0 = time.process_time()
        self.first.accept(block)
        self._blocks.append(block)
        self._cpu_s += time.process_time() - t0

    def result(self, *, end_of_speech_at: float | None = None) -> Transcript:
        t0 = time.process_time()
        blocks, self._blocks = self._blocks, []
        out = self.first.result(end_of_speech_at=end_of_speech_at)
        if out.reason in SECOND_HEARING:
            self.asked += 1
            self.second.reset()
            for b in blocks:
                self.second.accept(b)
            samples = np.concatenate([np.zeros(0, np.int16), *(b.samples for b in blocks)])
            out = self.second.result(end_of_speech_at=end_of_speech_at, **self._proposal(samples))
        return self._done(out, t0, sum(len(b.samples) for b in blocks) / SAMPLE_RATE_HZ)

    def _proposal(self, samples: np.ndarray) -> dict[str, str | None]:
        """The ``proposal=`` keyword for ``second``, when there is a proposer."""
        return {} if self.proposer is None else {"proposal": self.proposer(samples)}

    def _done(self, out: Transcript, t0: float, audio_s: float) -> Transcript:
        self._cpu_s += time.process_time() - t0
        self._audio_s += audio_s
        rtf = self._cpu_s / self._audio_s if self._audio_s else 0.0
        return dataclasses.replace(out, engine=self.name, rtf=rtf)
