"""The voice panel's feed: today's speech front end, behind one small adapter.

Why an adapter: the app only needs a stream of typed voice events (listening state, level,
speech begun, utterance heard with its n-best and confidence, noise warning). They are made from
the speech pipeline's events (``app.build_speech_pipeline``, ``SpeechStarted`` and ``Heard``) on
the audio of ``assistant.tui.speech.open_audio`` (microphone, file or stdin), metered on the way.
``VoiceFeed.run`` blocks: the app runs it in a worker thread.

While the assistant speaks (``spoke_recently()``, from the ``Speaker``), what the microphone
hears is shown but ignored unless it is a stop, so the assistant never takes its own voice for a
command.
"""

from __future__ import annotations

import contextlib
import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from assistant.speech.levels import frame_energy_db

_LOGGER = logging.getLogger(__name__)

ListeningState = Literal["off", "listening", "hearing", "deciding", "paused"]
LEVEL_EVERY_S = 0.05
"""At most this often a level is reported (20 a second: the meter looks live)."""
NO_SPEECH = "the audio ended, no speech in it"
"""The Voice panel's word when a source ended with nothing said (a silent or wrong file)."""


@dataclass(frozen=True, slots=True)
class ListeningChanged:
    state: ListeningState
    detail: str = ""


@dataclass(frozen=True, slots=True)
class LevelMeasured:
    db: float
    """dBFS of the latest audio (silence −100)."""


@dataclass(frozen=True, slots=True)
class SpeechBegan:
    """Someone started speaking (not the assistant): a moving arm halts on it, as anything
    said during a move may be a stop (the speech pipeline's ``SpeechStarted``)."""

    at: float
    """``time.monotonic()`` when the speech was captured."""


@dataclass(frozen=True, slots=True)
class UtteranceRecognized:
    heard: Any
    """An ``assistant.speech.types.Heard``: transcript with n-best and confidence, and parse."""
    ignored: bool = False
    """Heard while the assistant itself spoke and not a stop: shown, never acted on."""


@dataclass(frozen=True, slots=True)
class NoiseWarned:
    text: str


VoiceEvent = ListeningChanged | LevelMeasured | SpeechBegan | UtteranceRecognized | NoiseWarned


class VoiceFeed:
    """Opens the audio source and turns what it hears into ``VoiceEvent``s.

    Args:
        source: ``mic``, ``-`` (raw PCM on stdin) or an audio file (``run --speech``).
        make_pipeline: builds the speech pipeline (``app.voice_pipeline``, the wiring's): it is
            called on the worker thread that listens, as loading a recognizer takes a second.
        device, push_to_talk: as ``run``'s options.
    """

    def __init__(
        self,
        source: str,
        make_pipeline: Callable[[], Any],
        *,
        device: str | int | None = None,
        push_to_talk: bool = False,
    ) -> None:
        self.source = source
        self.push_to_talk = push_to_talk
        self._make_pipeline = make_pipeline
        self._device = device
        self.spoke_recently: Callable[[], bool] = lambda: False
        """True while the assistant speaks (``Speaker.spoke_recently``): only a stop is taken."""
        self.paused = threading.Event()
        """Set when the user turned listening off (utterances are dropped)."""
        self._listening: Any = None
        self._talking = False
        self._closed = threading.Event()

    def run(self, emit: Callable[[VoiceEvent], None]) -> None:
        """Listen until the source ends or ``close`` is called; report through ``emit``.

        Raises:
            AudioUnavailable, AudioFormatError: the source cannot be opened (before any event).
        """
        from assistant.dialogue.prompts import noise_hint
        from assistant.speech.endpoint import SpeechStarted
        from assistant.tui.speech import open_audio

        pipeline = self._make_pipeline()
        with contextlib.ExitStack() as stack:
            stack.callback(pipeline.close)
            # Not open_audio's push-to-talk: it reads Enter from stdin, which is the app's.
            stream, source = open_audio(stack, self.source, device=self._device)
            if hasattr(stream, "press"):
                self._listening = stream
            emit(ListeningChanged("listening", pipeline.name))
            heard_any = False
            for event in pipeline.events(self._metered(stream, emit), source=source):
                if self._closed.is_set():
                    break
                if isinstance(event, SpeechStarted):
                    if not self.spoke_recently():
                        emit(SpeechBegan(event.at))
                    emit(ListeningChanged("hearing"))
                    continue
                heard = event
                heard_any = True
                ignored = not heard.parse.is_stop and (
                    self.spoke_recently() or self.paused.is_set()
                )
                emit(ListeningChanged("deciding"))
                emit(UtteranceRecognized(heard, ignored=ignored))
                if not heard.parse.accepted and not ignored:
                    hint = noise_hint(heard.utterance.snr_db)
                    if hint:
                        emit(NoiseWarned(hint))
                emit(ListeningChanged("paused" if self.paused.is_set() else "listening"))
        emit(ListeningChanged("off", "the audio ended" if heard_any else NO_SPEECH))

    def _metered(self, stream: Any, emit: Callable[[VoiceEvent], None]) -> Any:
        """The stream as it is, reporting the level of its blocks ``LEVEL_EVERY_S`` apart."""
        last = 0.0
        for item in stream:
            samples = getattr(item, "samples", None)
            if samples is not None and len(samples):
                now = time.monotonic()
                if now - last >= LEVEL_EVERY_S:
                    last = now
                    emit(LevelMeasured(frame_energy_db(np.asarray(samples))))
            yield item

    def talk(self) -> bool:
        """Push-to-talk: start or end an utterance; returns whether the user is now talking."""
        if self._listening is None:
            return False
        if self._talking:
            self._listening.release()
        else:
            self._listening.press()
        self._talking = not self._talking
        return self._talking

    def close(self) -> None:
        """End ``run`` at the next utterance (or at once in push-to-talk)."""
        self._closed.set()
        if self._listening is not None:
            self._listening.stop()
