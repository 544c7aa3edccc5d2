"""Endpointing: split a continuous 16 kHz stream into utterances, by Silero VAD.

Silero VAD is a small network trained on real people's speech in many languages and noises; it
gives every 32 ms window of audio a probability of speech. The endpointer uses Silero's own
thresholds, Kaldi's shortest endpoint rule, and no threshold fitted to our recordings:

- an utterance *opens* on the first window at ``onset_probability`` (Silero's threshold, 0.5)
  or above; it starts ``pre_roll_ms`` before that window, so a soft onset is kept;
- it stays open while windows score at least ``offset_probability`` (Silero's threshold less
  0.15) and *closes* after ``end_silence_ms`` below it (a pause inside a command is shorter), or
  at ``max_utterance_s``; it keeps ``trailing_silence_ms`` of the closing silence. From that
  point on, what it will hold is known, and a ``Drafted`` event says so: the recognizer can
  start on it while the endpointer waits out the rest;
- a draft that is already a whole command, heard with confidence (``complete``, asked once
  ``settle_silence_ms`` of silence have passed), closes the utterance there: the arm answers a
  clear "move left" without the rest of the closing silence, which stays for what is unclear
  or unfinished ("move ... left");
- a closed utterance with less than ``min_speech_ms`` of windows at the onset probability is
  dropped (a click, a knock).

Short words said by people ("up" is 150–200 ms) and quiet microphones are heard: an earlier
endpointer (webrtcvad with an energy gate and a minimum voiced length chosen on synthetic voices)
dropped three of twenty real people's command words before any recognizer saw them
(docs/speech.md). Key presses score under 0.11, so typing beside the microphone opens nothing.

Push-to-talk mode: ``press()`` opens and ``release()`` closes an utterance; everything between
(plus the pre-roll) is the utterance, speech or not, up to ``max_utterance_s``.

Each utterance also says how far its speech stood above the room's background
(``Utterance.snr_db``), so that a command lost to noise can be told so.
"""

from __future__ import annotations

import logging
import math
import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from assistant.speech.levels import SILENCE_DB, NoiseFloor, frame_energy_db, raised
from assistant.speech.types import SAMPLE_RATE_HZ, AudioBlock, Source, Utterance

_LOGGER = logging.getLogger(__name__)

WINDOW_SAMPLES = 512
"""Silero VAD's window at 16 kHz (32 ms)."""
WINDOW_MS = 1000 * WINDOW_SAMPLES / SAMPLE_RATE_HZ
SPEECH_LEVEL_PERCENTILE = 90
"""An utterance's speech level is this percentile of its window energies (``snr_db``)."""


@dataclass(frozen=True, slots=True)
class EndpointerConfig:
    """Endpointer parameters; see the module docstring for what each one does."""

    mode: str = "continuous"
    """``continuous`` (the voice detector opens and closes) or ``push`` (press/release)."""
    onset_probability: float = 0.5
    """Silero's speech probability at which a window is speech (Silero's own default)."""
    offset_probability: float = 0.35
    """Below this, an open utterance's window is silence (Silero's default: onset less 0.15)."""
    end_silence_ms: int = 500
    """Milliseconds of silence that close an utterance (Kaldi's shortest endpoint rule)."""
    trailing_silence_ms: int = 160
    """Milliseconds of closing silence kept in an utterance; the recognizer starts on it then."""
    settle_silence_ms: int = 200
    """Milliseconds of silence that close an utterance whose draft is ``complete``."""
    pre_roll_ms: int = 300
    """Milliseconds kept before the opening window."""
    max_utterance_s: float = 8.0
    """Seconds after which an utterance is closed whatever it holds."""
    min_speech_ms: int = 100
    """Milliseconds of speech below which a closed utterance is dropped (continuous mode)."""
    floor_window_s: float = 3.0
    """Seconds of history from which the noise floor (10th percentile energy) is estimated."""

    def __post_init__(self) -> None:
        if self.mode not in ("continuous", "push"):
            raise ValueError(f"expected mode 'continuous' or 'push', actually: {self.mode!r}")
        if not 0 < self.offset_probability <= self.onset_probability < 1:
            raise ValueError("expected 0 < offset_probability <= onset_probability < 1")
        if self.end_silence_ms < WINDOW_MS or self.max_utterance_s <= 0:
            raise ValueError("end_silence_ms and max_utterance_s must be positive")
        if not WINDOW_MS <= self.trailing_silence_ms <= self.end_silence_ms:
            raise ValueError("trailing_silence_ms must be between one window and end_silence_ms")
        if not self.trailing_silence_ms <= self.settle_silence_ms <= self.end_silence_ms:
            raise ValueError(
                "settle_silence_ms must be between trailing_silence_ms and end_silence_ms"
            )


@dataclass(frozen=True, slots=True)
class SpeechStarted:
    """An utterance opened: someone started speaking (a moving arm halts on it)."""

    start_s: float
    """Seconds from the start of the stream to the first window heard as speech."""
    at: float
    """``time.monotonic()`` when that window was captured (or handled)."""


@dataclass(frozen=True, slots=True)
class Drafted:
    """The open utterance as it will close if no more speech comes."""

    utterance: Utterance


@dataclass(frozen=True, slots=True)
class Closed:
    """An utterance closed, with enough speech in it to be recognized."""

    utterance: Utterance


EndpointEvent = SpeechStarted | Drafted | Closed


def _windows(ms: float) -> int:
    return max(1, math.ceil(ms / WINDOW_MS - 1e-9))


class Endpointer:
    """Turns blocks into endpoint events; feed it blocks, act on what ``feed`` returns.

    Args:
        config: the parameters.
        source: recorded in each ``Utterance``.
        path: recorded in each ``Utterance`` (the file replayed), or None.
        clock: gives ``end_of_speech_at`` (``time.monotonic`` unless a test injects one) for
            blocks that do not say when they were captured (``AudioBlock.captured_at``).
        complete: asked of a draft after ``settle_silence_ms`` of silence: True when it is a
            whole command heard with confidence, and closes the utterance there (None: every
            utterance waits out ``end_silence_ms``). It may block until it knows.

    Raises:
        AudioUnavailable: Silero VAD cannot be loaded (continuous mode needs it).
    """

    def __init__(
        self,
        config: EndpointerConfig | None = None,
        *,
        source: Source = "microphone",
        path: str | None = None,
        clock: Callable[[], float] = time.monotonic,
        complete: Callable[[Utterance], bool] | None = None,
    ):
        self.config = cfg = config or EndpointerConfig()
        self._complete = complete
        self._vad = None
        if cfg.mode == "continuous":
            from assistant.speech.silero import SpeechDetector

            self._vad = SpeechDetector()
        self._source: Source = source
        self._path = path
        self._clock = clock
        self._captured_at: float | None = None
        self._at = 0.0
        """``time.monotonic()`` of the capture of the end of the window being handled."""
        self._speech_end_at = 0.0
        """... of the end of the open utterance's last window heard as speech."""
        self._draft: Utterance | None = None
        self._pending = np.zeros(0, np.int16)
        self._t = 0.0
        """Seconds of stream consumed into windows so far."""
        self._floor = NoiseFloor(_windows(cfg.floor_window_s * 1000), min_frames=3)
        self._ring: deque[tuple[np.ndarray, float]] = deque(maxlen=_windows(cfg.pre_roll_ms))
        """Recent windows before an utterance, each with its energy (dBFS)."""
        self._collected: list[np.ndarray] | None = None
        self._energies: list[float] = []
        self._start_s = 0.0
        self._speech = 0
        """Windows of the open utterance at the onset probability or above."""
        self._silent_run = 0
        self._open_floor_db = SILENCE_DB

    # ---- push-to-talk --------------------------------------------------------------------
    def press(self) -> None:
        """Open an utterance now (push mode), keeping the pre-roll before it."""
        if self._collected is None:
            self._open()

    def release(self) -> list[EndpointEvent]:
        """Close the utterance opened by ``press`` (nothing if none was open)."""
        return self._close()

    # ---- streaming -----------------------------------------------------------------------
    def feed(self, block: AudioBlock) -> list[EndpointEvent]:
        """Consume one block; return what happened in it (usually nothing)."""
        if block.sample_rate_hz != SAMPLE_RATE_HZ:
            raise ValueError(
                f"expected {SAMPLE_RATE_HZ} Hz blocks, actually: {block.sample_rate_hz}"
            )
        self._captured_at = block.captured_at
        data = np.concatenate([self._pending, np.asarray(block.samples, np.int16).ravel()])
        events: list[EndpointEvent] = []
        n = len(data) // WINDOW_SAMPLES
        now = self._now()
        for i in range(n):
            self._at = now - (len(data) - (i + 1) * WINDOW_SAMPLES) / SAMPLE_RATE_HZ
            events.extend(self._window(data[i * WINDOW_SAMPLES : (i + 1) * WINDOW_SAMPLES]))
        self._pending = data[n * WINDOW_SAMPLES :]
        return events

    def flush(self) -> list[EndpointEvent]:
        """End of stream: close an open utterance (if it holds enough speech)."""
        if self._collected is not None and len(self._pending):
            self._collected.append(self._pending)
        self._pending = np.zeros(0, np.int16)
        if self._collected is None:
            return []
        if self.config.mode == "continuous" and self._speech < _windows(self.config.min_speech_ms):
            return self._drop()
        return self._close()

    # ---- internals -----------------------------------------------------------------------
    def _window(self, window: np.ndarray) -> list[EndpointEvent]:
        cfg = self.config
        energy = frame_energy_db(window)
        self._floor.add(energy)
        self._t += WINDOW_MS / 1000
        if cfg.mode == "push":
            if self._collected is None:
                self._ring.append((window, energy))
                return []
            self._collected.append(window)
            self._energies.append(energy)
            return self._close() if self._too_long() else []
        assert self._vad is not None
        p = self._vad.process(raised(window, self._floor.level))
        if self._collected is None:
            self._ring.append((window, energy))
            if p < cfg.onset_probability:
                return []
            self._open()
            self._speech = 1
            self._speech_end_at = self._at
            return [SpeechStarted(self._t - WINDOW_MS / 1000, self._at)]
        self._collected.append(window)
        self._energies.append(energy)
        self._speech += p >= cfg.onset_probability
        if p >= cfg.offset_probability:
            self._silent_run = 0
            self._draft = None
            self._speech_end_at = self._at
        else:
            self._silent_run += 1
        enough = self._speech >= _windows(cfg.min_speech_ms)
        if self._too_long():
            return self._close() if enough else self._drop()
        if self._silent_run >= _windows(cfg.end_silence_ms):
            return self._close() if enough else self._drop()
        events: list[EndpointEvent] = []
        if enough and self._draft is None and self._silent_run == _windows(cfg.trailing_silence_ms):
            self._draft = self._utterance(np.concatenate(self._collected))
            events.append(Drafted(self._draft))
        if (
            self._draft is not None
            and self._complete is not None
            and self._silent_run == _windows(cfg.settle_silence_ms)
            and self._complete(self._draft)
        ):
            events += self._close()
        return events

    def _too_long(self) -> bool:
        assert self._collected is not None
        return len(self._collected) >= _windows(self.config.max_utterance_s * 1000)

    def _now(self) -> float:
        return self._clock() if self._captured_at is None else self._captured_at

    def _open(self) -> None:
        self._collected = [w for w, _ in self._ring]
        self._energies = [e for _, e in self._ring]
        self._start_s = self._t - len(self._collected) * WINDOW_MS / 1000
        self._ring.clear()
        self._speech = 0
        self._silent_run = 0
        self._draft = None
        self._open_floor_db = self._floor.level

    def _drop(self) -> list[EndpointEvent]:
        _LOGGER.debug("dropped an utterance with %d windows of speech", self._speech)
        self._collected = None
        if self._vad is not None:
            self._vad.reset()
        return []

    def _close(self) -> list[EndpointEvent]:
        if self._collected is None:
            return []
        if self.config.mode == "continuous":
            extra = self._silent_run - _windows(self.config.trailing_silence_ms)
            if extra > 0:
                keep = len(self._energies) - extra
                del self._collected[keep:], self._energies[keep:]
        samples = np.concatenate(self._collected) if self._collected else np.zeros(0, np.int16)
        utt = self._utterance(samples)
        self._collected = None
        if self._vad is not None:
            self._vad.reset()
        _LOGGER.debug("utterance %.2f..%.2f s", utt.start_s, utt.end_s)
        return [Closed(utt)]

    def _snr_db(self) -> float | None:
        """The utterance's speech level over the noise floor (None: no floor known).

        The floor is the lower of the one when the utterance opened and when it closed, so that
        speech from the first sample of a stream is not taken for the background."""
        floor = min(self._open_floor_db, self._floor.level)
        if not self._energies or floor <= SILENCE_DB:
            return None
        return float(np.percentile(self._energies, SPEECH_LEVEL_PERCENTILE)) - floor

    def _utterance(self, samples: np.ndarray) -> Utterance:
        """The open utterance with these samples, closed now."""
        start = max(0.0, self._start_s)
        return Utterance(
            samples=samples,
            start_s=start,
            end_s=start + len(samples) / SAMPLE_RATE_HZ,
            source=self._source,
            path=self._path,
            end_of_speech_at=self._speech_end_at if self._vad is not None else self._now(),
            snr_db=self._snr_db(),
        )


def utterances(
    blocks: Iterable[AudioBlock],
    *,
    config: EndpointerConfig | None = None,
    source: Source = "file",
    path: str | None = None,
) -> Iterator[Utterance]:
    """The utterances the endpointer closes in ``blocks`` (no recognizer involved)."""
    endpointer = Endpointer(config, source=source, path=path)
    for block in blocks:
        for event in endpointer.feed(block):
            if isinstance(event, Closed):
                yield event.utterance
    for event in endpointer.flush():
        if isinstance(event, Closed):
            yield event.utterance


__all__ = [
    "Closed",
    "Drafted",
    "EndpointEvent",
    "Endpointer",
    "EndpointerConfig",
    "SpeechStarted",
    "utterances",
]
