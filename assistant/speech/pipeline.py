"""The one speech pipeline: source → endpointer → gate → denoise → recognizer → stop → decision.

Every front end hears through it: ``run --speech`` (microphone, file played in real time,
stdin), ``replay``, the benchmarks and the tests. Each stage is a small object with one job:

- the source gives 16 kHz int16 ``AudioBlock``s, and in push-to-talk the ``PRESS``/``RELEASE``
  markers in order with them (``microphone.Listening``, ``sources.blocks_of``...);
- the endpointer (``endpoint.Endpointer``, Silero VAD) says when speech starts, drafts the
  utterance while it waits out the closing silence, and closes it;
- the speech gate drops a push-to-talk press with no speech in it (the continuous endpointer
  opens only on speech);
- RNNoise cleans the utterance for an engine that needs it (PocketSphinx in noise; Whisper
  hears the audio as it is);
- the recognizer (``Recognizer``) gives an n-best list with confidences, on a worker thread that
  starts on the draft, so only what remains of the closing silence is waited for; a draft
  decided as a command to carry out at once (or a stop) closes the utterance after
  ``settle_silence_ms``, the rest of the closing silence is left for the unclear;
- for an engine that does not weigh "stop" on every utterance (PocketSphinx, Vosk), Whisper
  does, and its verdict is mixed in (``stopcheck.StopCheck``);
- ``hear.decide`` turns that into what the dialogue acts on: a stop, a command to execute or to
  confirm, or a refusal.

``events`` yields ``SpeechStarted`` the moment someone starts speaking (a front end halts a
moving arm on it: anything may be a stop) and ``Heard`` when an utterance is decided.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

from assistant.language.types import ParseKind
from assistant.speech.endpoint import (
    Closed,
    Drafted,
    Endpointer,
    EndpointerConfig,
    EndpointEvent,
    SpeechStarted,
)
from assistant.speech.hear import Parser, heard_from
from assistant.speech.stopcheck import StopCheck
from assistant.speech.types import AudioBlock, Heard, Recognizer, Source, Transcript, Utterance
from assistant.speech.voice import VoiceMemory

_LOGGER = logging.getLogger(__name__)

PRESS, RELEASE = "press", "release"
"""Push-to-talk markers in a stream of blocks: start and end an utterance."""

SpeechEvent = SpeechStarted | Heard
StreamItem = AudioBlock | str


class SpeechPipeline:
    """Audio in, ``SpeechStarted`` and ``Heard`` out (module docstring).

    Args:
        recognizer: any ``Recognizer`` (``engines.make_recognizer``); only the pipeline's worker
            thread calls it.
        parser: the command parser, with the user's phrasebook.
        config: endpointer parameters (``mode="push"`` for push-to-talk).
        denoise: clean each utterance with RNNoise before the recognizer hears it.
        stop_check: a second ear for "stop" (``stopcheck.StopCheck``), for an engine that does
            not weigh it on every utterance itself.
        phrases_for: the recognizer's phrases given the user's taught ones
            (``phrases.grammar_phrases``); given, the recognizer follows the parser's phrase book,
            so a phrase taught during the session is heard from the next utterance on.
        voice: the person's own takes (``voice.VoiceMemory``), weighed in each decision.
    """

    def __init__(
        self,
        recognizer: Recognizer,
        parser: Parser,
        *,
        config: EndpointerConfig | None = None,
        denoise: bool = False,
        stop_check: StopCheck | None = None,
        phrases_for: Callable[[Iterable[str]], list[str]] | None = None,
        voice: VoiceMemory | None = None,
    ):
        self.recognizer = recognizer
        self.stop_check = stop_check
        self.parser = parser
        self.config = config or EndpointerConfig()
        self._denoiser = None
        if denoise:
            from assistant.speech.denoise import open_denoiser

            self._denoiser = open_denoiser()
        self._gate = None
        if self.config.mode == "push":
            from assistant.speech.silero import SpeechDetector

            self._gate = SpeechDetector()
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="recognize")
        self._draft: tuple[Utterance, Future[Transcript]] | None = None
        self._settled: Heard | None = None
        """The draft decided when the endpointer asked ``_complete`` (the utterance it closes)."""
        self.drafts = 0
        """Utterances decoded from their draft, before they closed."""
        self.settled = 0
        """Utterances closed early: their draft was a command to carry out at once."""
        self._phrases_for = phrases_for
        self._taught_version = self._phrasebook_version()
        self.voice = voice

    @property
    def name(self) -> str:
        """The recognizer's name."""
        return self.recognizer.name

    @property
    def denoising(self) -> bool:
        """True when utterances are cleaned by RNNoise before the recognizer hears them."""
        return self._denoiser is not None

    def events(
        self, stream: Iterable[StreamItem], *, source: Source, path: str | None = None
    ) -> Iterator[SpeechEvent]:
        """Listen to ``stream`` to its end: yield when speech starts and what each utterance
        was heard as."""
        endpointer = Endpointer(self.config, source=source, path=path, complete=self._complete)
        for item in stream:
            if item == PRESS:
                endpointer.press()
                continue
            found = endpointer.release() if item == RELEASE else endpointer.feed(item)  # type: ignore[arg-type]
            yield from self._on(found)
        yield from self._on(endpointer.flush())

    def heard(
        self, stream: Iterable[StreamItem], *, source: Source, path: str | None = None
    ) -> Iterator[Heard]:
        """``events`` without ``SpeechStarted``: what each utterance was heard as."""
        for event in self.events(stream, source=source, path=path):
            if isinstance(event, Heard):
                yield event

    def hear_file(self, path: Path | str) -> list[Heard]:
        """Every utterance of an audio file, heard.

        Raises:
            AudioFormatError: the file is missing, empty, corrupt or not audio.
        """
        from assistant.speech.sources import file_blocks

        return list(self.heard(file_blocks(path), source="file", path=str(path)))

    def hear(self, utterance: Utterance) -> Heard:
        """One utterance already cut (a whole recording, a push-to-talk press), heard."""
        return heard_from(utterance, self._worker.submit(self._transcribe, utterance).result(),
                          self.parser, self.voice)  # fmt: skip

    def close(self) -> None:
        """Stop the worker thread (after the decode in progress, if any)."""
        self._worker.shutdown(wait=True, cancel_futures=True)

    def __enter__(self) -> SpeechPipeline:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ---- stages ----------------------------------------------------------------------------
    def _on(self, found: list[EndpointEvent]) -> Iterator[SpeechEvent]:
        for event in found:
            if isinstance(event, SpeechStarted):
                yield event
            elif isinstance(event, Drafted):
                self._drafted(event.utterance)
            elif isinstance(event, Closed):
                yield self._closed(event.utterance)

    def _drafted(self, utterance: Utterance) -> Future[Transcript]:
        """Start decoding the draft (once: ``_complete`` may have started it already)."""
        if self._draft is None or not _same(self._draft[0], utterance):
            self._draft = (utterance, self._worker.submit(self._transcribe, utterance))
        return self._draft[1]

    def _complete(self, draft: Utterance) -> bool:
        """The endpointer asks, after ``settle_silence_ms``: is the draft a command to carry out
        at once, or a stop? Waits for its decode."""
        heard = self._decided(draft, self._drafted(draft).result())
        if heard.ask or heard.parse.kind is ParseKind.REJECTED:
            return False
        self._settled = heard
        return True

    def _closed(self, utterance: Utterance) -> Heard:
        draft, self._draft = self._draft, None
        settled, self._settled = self._settled, None
        if settled is not None and _same(settled.utterance, utterance):
            self.drafts += 1
            self.settled += 1
            return settled
        if draft is not None and _same(draft[0], utterance):
            self.drafts += 1
            transcript = draft[1].result()
        else:
            transcript = self._worker.submit(self._transcribe, utterance).result()
        return self._decided(utterance, transcript)

    def _decided(self, utterance: Utterance, transcript: Transcript) -> Heard:
        if utterance.end_of_speech_at:
            latency = (time.monotonic() - utterance.end_of_speech_at) * 1e3
            transcript = dataclasses.replace(transcript, latency_ms=latency)
        return heard_from(utterance, transcript, self.parser, self.voice)

    def _phrasebook_version(self) -> object:
        book = getattr(self.parser, "phrasebook", None)
        return None if book is None else book.version

    def _follow_phrasebook(self) -> None:
        """Hold the recognizer to the phrases taught so far (on the worker thread)."""
        version = self._phrasebook_version()
        if self._phrases_for is None or version == self._taught_version:
            return
        self._taught_version = version
        taught = self.parser.phrasebook.phrases()  # type: ignore[attr-defined]
        try:
            self.recognizer.set_phrases(self._phrases_for(taught))
        except Exception:  # the phrases heard so far stay; the typed phrase still works
            _LOGGER.exception("the recognizer could not take the taught phrases")
            return
        _LOGGER.info("the recognizer now hears %d taught phrases", len(taught))

    def _transcribe(self, utterance: Utterance) -> Transcript:
        """Gate, denoise, recognize, check for a stop (on the worker thread)."""
        self._follow_phrasebook()
        if self._gate is not None and self._gate.speech_ms(utterance.samples) < (
            self.config.min_speech_ms
        ):
            return Transcript("", 0.0, (), self.recognizer.name, 0.0, 0.0, "no_speech")
        heard = utterance
        if self._denoiser is not None:
            heard = dataclasses.replace(utterance, samples=self._denoiser.whole(utterance.samples))
        transcript = self.recognizer.transcribe(heard)
        if self.stop_check is not None:
            transcript = self.stop_check.checked(utterance, transcript)
        return transcript


def _same(a: Utterance, b: Utterance) -> bool:
    """Whether two cuts of the stream hold the same audio (a draft and the utterance closed)."""
    return a.start_s == b.start_s and len(a.samples) == len(b.samples)
