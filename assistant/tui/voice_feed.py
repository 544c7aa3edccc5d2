"""The voice panel's feed: today's speech front end, behind one small adapter.

Why an adapter: the app only needs a stream of typed voice events (listening state, level,
utterance heard with its n-best and confidence, noise warning). Today they are made from
``assistant.tui.speech.open_utterances`` (microphone, file or stdin), the ``EarlyRecognizer``'s
drafts and ``assistant.speech.hear``; when the speech pipeline emits such events itself, this
module is the one to re-point. ``VoiceFeed.run`` blocks: the app runs it in a worker thread.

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
LEVEL_WINDOW_S = 0.1
"""The level shown is that of the last this-many seconds of the utterance being heard."""
LEVEL_EVERY_S = 0.05
"""At most this often a level is reported (20 a second: the meter looks live)."""


@dataclass(frozen=True, slots=True)
class ListeningChanged:
    state: ListeningState
    detail: str = ""


@dataclass(frozen=True, slots=True)
class LevelMeasured:
    db: float
    """dBFS of the latest audio (silence −100)."""


@dataclass(frozen=True, slots=True)
class UtteranceRecognized:
    heard: Any
    """An ``assistant.speech.types.Heard``: transcript with n-best and confidence, and parse."""
    ignored: bool = False
    """Heard while the assistant itself spoke and not a stop: shown, never acted on."""


@dataclass(frozen=True, slots=True)
class NoiseWarned:
    text: str


VoiceEvent = ListeningChanged | LevelMeasured | UtteranceRecognized | NoiseWarned


class VoiceFeed:
    """Opens the audio source and turns what it hears into ``VoiceEvent``s.

    Args:
        source: ``mic``, ``-`` (raw PCM on stdin) or an audio file (``run --speech``).
        parser: the session's parser (``Assistant.parser``).
        engine, vosk_model, whisper_model, extra_phrases: the recogniser (``make_recognizer``).
        device, push_to_talk, denoise: as ``run``'s options.
    """

    def __init__(
        self,
        source: str,
        parser: Any,
        *,
        engine: str = "auto",
        vosk_model: Any = None,
        whisper_model: Any = None,
        extra_phrases: list[str] | None = None,
        device: str | int | None = None,
        push_to_talk: bool = False,
        denoise: bool = True,
    ) -> None:
        self.source = source
        self.push_to_talk = push_to_talk
        self._parser = parser
        self._engine = (engine, vosk_model, whisper_model, list(extra_phrases or []))
        self._device = device
        self._denoise = denoise
        self.spoke_recently: Callable[[], bool] = lambda: False
        """True while the assistant speaks (``Speaker.spoke_recently``): only a stop is taken."""
        self.paused = threading.Event()
        """Set when the user turned listening off (utterances are dropped)."""
        self._listening: Any = None
        self._talking = False
        self._closed = threading.Event()
        self.recognizer_name = ""

    def run(self, emit: Callable[[VoiceEvent], None]) -> None:
        """Listen until the source ends or ``close`` is called; report through ``emit``.

        Raises:
            AudioUnavailable, AudioFormatError: the source cannot be opened (before any event).
        """
        from assistant.dialogue.prompts import noise_hint
        from assistant.speech.early import EarlyRecognizer
        from assistant.speech.engines import make_recognizer
        from assistant.speech.hear import hear
        from assistant.tui.prompt import heard_is_stop
        from assistant.tui.speech import open_utterances

        engine, vosk_model, whisper_model, phrases = self._engine
        recognizer = EarlyRecognizer(
            make_recognizer(
                engine, extra_phrases=phrases, vosk_model=vosk_model, whisper_model=whisper_model
            )
        )
        self.recognizer_name = recognizer.name
        last_level = [0.0]

        def on_draft(utterance: Any) -> None:
            recognizer.draft(utterance)
            now = time.monotonic()
            if now - last_level[0] >= LEVEL_EVERY_S:
                last_level[0] = now
                tail = utterance.samples[-int(16_000 * LEVEL_WINDOW_S) :]
                if len(tail):
                    emit(LevelMeasured(frame_energy_db(np.asarray(tail))))
                emit(ListeningChanged("hearing"))

        with contextlib.ExitStack() as stack:
            stack.callback(recognizer.close)
            if self.push_to_talk and self.source == "mic":
                # Not open_utterances' push-to-talk: it reads Enter from stdin, which is the app's.
                utterances = self._open_push(stack, on_draft)
            else:
                utterances = open_utterances(
                    stack,
                    self.source,
                    device=self._device,
                    denoise=self._denoise,
                    on_draft=on_draft,
                )
            emit(ListeningChanged("listening", recognizer.name))
            for utterance in utterances:
                if self._closed.is_set():
                    break
                emit(ListeningChanged("deciding"))
                heard = hear(utterance, recognizer, self._parser)
                emit(LevelMeasured(frame_energy_db(np.asarray(utterance.samples))))
                stop = heard_is_stop(heard)
                ignored = not stop and (self.spoke_recently() or self.paused.is_set())
                emit(UtteranceRecognized(heard, ignored=ignored))
                if heard.parse.kind == "rejected" and not ignored:
                    hint = noise_hint(heard.utterance.snr_db)
                    if hint:
                        emit(NoiseWarned(hint))
                emit(ListeningChanged("paused" if self.paused.is_set() else "listening"))
        emit(ListeningChanged("off", "the audio ended"))

    def _open_push(self, stack: contextlib.ExitStack, on_draft: Any) -> Any:
        from assistant.speech.endpoint import EndpointerConfig
        from assistant.speech.microphone import open_microphone

        self._listening = stack.enter_context(
            open_microphone(
                self._device,
                mode="push",
                config=EndpointerConfig(denoise=self._denoise),
                on_draft=on_draft,
            )
        )
        return self._listening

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
