"""Endpointing: split a continuous 16 kHz stream into utterances with a real voice detector.

A 30 ms frame counts as voiced when webrtcvad says so AND its energy stands above the running
noise floor by ``energy_margin_db`` — webrtcvad alone fires on loud steady noise (fans, hum,
white noise), the energy gate alone on any bang; together they track speech in noise.

Continuous mode (the parameters, all in ``EndpointerConfig``):

- an utterance *opens* when at least ``start_voiced_ms`` of the last ``start_window_ms`` are
  voiced; it starts ``pre_roll_ms`` before that window, so a clipped or soft onset is kept;
- it *closes* after ``end_silence_ms`` of unvoiced frames (a pause inside a command is shorter),
  or when it reaches ``max_utterance_s`` (a long noise never blocks the stream), and keeps
  ``trailing_silence_ms`` of that silence; from that point on, what it will hold is known, and
  ``on_draft`` is told (``early``: the recognizer starts on it before the close);
- an utterance with less than ``min_voiced_ms`` voiced in total is dropped (a click, a knock);
  so is one in which Silero VAD hears less than ``min_speech_ms`` of speech (``silero``: a
  keyboard's clicks pass webrtcvad and the energy gate, but hold no speech), and in the others
  what Silero hears as no speech is turned down to ``non_speech_gain``.

Push-to-talk mode: ``press()`` opens and ``release()`` closes an utterance; everything between
(plus the pre-roll) is the utterance, voiced or not, up to ``max_utterance_s``.

Each utterance also says how far its speech stood above the room's background
(``Utterance.snr_db``), so that a command lost to noise can be told so.
"""

from __future__ import annotations

import logging
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from assistant.speech.levels import SILENCE_DB, NoiseFloor, frame_energy_db
from assistant.speech.silero import speech_ms
from assistant.speech.types import SAMPLE_RATE_HZ, AudioBlock, Draft, Source, Utterance

_LOGGER = logging.getLogger(__name__)

FRAME_MS = 30
FRAME_SAMPLES = SAMPLE_RATE_HZ * FRAME_MS // 1000
SPEECH_LEVEL_PERCENTILE = 90
"""An utterance's speech level is this percentile of its frame energies: the loud part of
whatever it holds, however much silence or pause surrounds the words (``Utterance.snr_db``)."""


@dataclass(frozen=True, slots=True)
class EndpointerConfig:
    """Endpointer parameters; see the module docstring for what each one does."""

    mode: str = "continuous"
    """``continuous`` (voice detector opens and closes) or ``push`` (press/release)."""
    aggressiveness: int = 2
    """webrtcvad aggressiveness 0..3 (3 rejects the most non-speech)."""
    start_window_ms: int = 300
    """Milliseconds of recent frames looked at to open an utterance."""
    start_voiced_ms: int = 150
    """Milliseconds of voiced frames within the window that open an utterance."""
    end_silence_ms: int = 500
    """Milliseconds of unvoiced frames that close an utterance."""
    trailing_silence_ms: int = 330
    """Milliseconds of the closing silence kept at the end of an utterance (at most
    ``end_silence_ms``). What the recognizer will decode is then known this long into the
    silence, and it can start on it (``on_draft``) while the endpointer waits out the rest:
    180 ms of decoding hidden in the wait. Chosen on the tuning voices (docs/speech.md): 240,
    330 and 420 recognize 126, 127 and 127 of their 220 commands, as many as the whole 500 ms
    (127), once the background words weigh 1e-5; 330 leaves the decode the longer head start."""
    pre_roll_ms: int = 300
    """Milliseconds kept before the opening window (a clipped start is not lost)."""
    max_utterance_s: float = 8.0
    """Seconds after which an utterance is closed whatever it holds."""
    min_voiced_ms: int = 210
    """Milliseconds of voiced frames below which a closed utterance is dropped."""
    min_speech_ms: int = 100
    """Milliseconds of speech, by Silero VAD, below which a closed utterance is dropped
    (continuous mode; 0 turns the check off). Every command fixture holds at least 256 ms; real
    key presses hold none (docs/speech.md)."""
    non_speech_gain: float = 0.3
    """Gain on the parts of a kept utterance that Silero hears as no speech, more than 96 ms from
    any it does (``silero.quiet_non_speech``); 1 leaves them as they are."""
    energy_margin_db: float = 3.0
    """Decibels a frame must stand above the noise floor to count as voiced."""
    floor_window_s: float = 3.0
    """Seconds of history from which the noise floor (10th percentile energy) is estimated."""
    denoise: bool = True
    """Run RNNoise (``denoise.Denoiser``) on the stream first, so that the voice detector and
    the recognizer both get the cleaned audio. Without RNNoise installed, a warning and none."""

    def __post_init__(self) -> None:
        if self.mode not in ("continuous", "push"):
            raise ValueError(f"expected mode 'continuous' or 'push', actually: {self.mode!r}")
        if not 0 <= self.aggressiveness <= 3:
            raise ValueError(f"expected aggressiveness 0..3, actually: {self.aggressiveness!r}")
        if self.start_voiced_ms > self.start_window_ms:
            raise ValueError("start_voiced_ms cannot exceed start_window_ms")
        if self.end_silence_ms < FRAME_MS or self.max_utterance_s <= 0:
            raise ValueError("end_silence_ms and max_utterance_s must be positive")
        if not FRAME_MS <= self.trailing_silence_ms <= self.end_silence_ms:
            raise ValueError("trailing_silence_ms must be between one frame and end_silence_ms")


def _frames(ms: float) -> int:
    return max(1, round(ms / FRAME_MS))


class Endpointer:
    """Turns blocks into utterances; feed it blocks, collect what ``feed`` returns.

    Args:
        config: the parameters.
        source: recorded in each ``Utterance``.
        path: recorded in each ``Utterance`` (the file replayed), or None.
        clock: gives ``end_of_speech_at`` (``time.monotonic`` unless a test injects one) for
            blocks that do not say when they were captured (``AudioBlock.captured_at``).
        on_draft: called with the utterance as it will be closed, the moment its closing
            silence reaches ``trailing_silence_ms``: a recognizer can start on it while the
            endpointer waits out the rest of ``end_silence_ms`` (``early.EarlyRecognizer``). If
            speech resumes, that draft is simply never closed. Continuous mode only.
    """

    def __init__(
        self,
        config: EndpointerConfig | None = None,
        *,
        source: Source = "microphone",
        path: str | None = None,
        clock: Callable[[], float] = time.monotonic,
        on_draft: Draft | None = None,
    ):
        import webrtcvad

        self.config = config or EndpointerConfig()
        self._vad = webrtcvad.Vad(self.config.aggressiveness)
        self._source: Source = source
        self._path = path
        self._clock = clock
        self._on_draft = on_draft
        self._draft: Utterance | None = None
        """The last draft handed to ``on_draft``, while the utterance may still close as it."""
        self._captured_at: float | None = None
        """When the block being consumed was captured (None: unknown, use ``clock``)."""
        self._pending = np.zeros(0, np.int16)
        self._t = 0.0
        """Seconds of stream consumed into frames so far."""
        cfg = self.config
        self._floor = NoiseFloor(_frames(cfg.floor_window_s * 1000), min_frames=3)
        self._window: deque[bool] = deque(maxlen=_frames(cfg.start_window_ms))
        self._ring: deque[tuple[np.ndarray, float]] = deque(
            maxlen=_frames(cfg.pre_roll_ms) + _frames(cfg.start_window_ms)
        )
        """Recent frames before an utterance, each with its energy (dBFS)."""
        self._collected: list[np.ndarray] | None = None
        self._energies: list[float] = []
        """The energy of each frame in ``_collected``, as measured for the voice detector."""
        self._start_s = 0.0
        self._voiced = 0
        self._silent_run = 0
        self._pressed = False
        self._open_floor_db = SILENCE_DB
        """The input's noise floor when the utterance opened: the background before the words."""
        self._denoiser = None
        if cfg.denoise:
            from assistant.speech.denoise import open_denoiser

            self._denoiser = open_denoiser()
        self._speech = None
        if cfg.min_speech_ms > 0 and cfg.mode == "continuous":
            from assistant.speech.silero import open_speech_detector

            self._speech = open_speech_detector()
        self._checked: tuple[int, np.ndarray | None] | None = None
        """(length, what ``_speech_of`` gave) for the last audio checked, so that a close that
        keeps its draft's audio is not checked twice."""
        self._raw = _RawHistory(
            int((cfg.max_utterance_s + (cfg.pre_roll_ms + cfg.start_window_ms) / 1000 + 1)
                * SAMPLE_RATE_HZ)
        )  # fmt: skip
        """The input before noise suppression, long enough for any utterance."""

    @property
    def denoising(self) -> bool:
        """True when the stream is cleaned by RNNoise before the voice detector sees it."""
        return self._denoiser is not None

    # ---- push-to-talk --------------------------------------------------------------------
    def press(self) -> None:
        """Open an utterance now (push mode), keeping the pre-roll before it."""
        if self._collected is None:
            self._open()
        self._pressed = True

    def release(self) -> list[Utterance]:
        """Close the utterance opened by ``press`` and return it (empty if none was open)."""
        self._pressed = False
        return self._close()

    # ---- streaming -----------------------------------------------------------------------
    @property
    def in_speech(self) -> bool:
        """True while an utterance is open."""
        return self._collected is not None

    def feed(self, block: AudioBlock) -> list[Utterance]:
        """Consume one block; return the utterances it closed (usually none, at most a few)."""
        if block.sample_rate_hz != SAMPLE_RATE_HZ:
            raise ValueError(
                f"expected {SAMPLE_RATE_HZ} Hz blocks, actually: {block.sample_rate_hz}"
            )
        self._captured_at = block.captured_at
        samples = np.asarray(block.samples, np.int16).ravel()
        if self._denoiser is not None:
            self._raw.add(samples)
            samples = self._denoiser.process(samples)
        return self._frames_of(samples)

    def _frames_of(self, samples: np.ndarray) -> list[Utterance]:
        data = np.concatenate([self._pending, samples])
        done: list[Utterance] = []
        n = len(data) // FRAME_SAMPLES
        for i in range(n):
            done.extend(self._frame(data[i * FRAME_SAMPLES : (i + 1) * FRAME_SAMPLES]))
        self._pending = data[n * FRAME_SAMPLES :]
        return done

    def flush(self) -> list[Utterance]:
        """End of stream: close an open utterance (if it holds enough speech)."""
        done = self._frames_of(self._denoiser.flush()) if self._denoiser is not None else []
        return done + self._finish()

    def _finish(self) -> list[Utterance]:
        if self._collected is not None and len(self._pending):
            self._collected.append(self._pending)
        self._pending = np.zeros(0, np.int16)
        if self._collected is None:
            return []
        if self.config.mode == "push":
            return self._close()
        return self._close() if self._voiced >= _frames(self.config.min_voiced_ms) else self._drop()

    # ---- internals -----------------------------------------------------------------------
    def _is_voiced(self, frame: np.ndarray, energy: float) -> bool:
        floor = self._floor.level
        self._floor.add(energy)
        if energy < -70.0:  # digital silence or near it: never speech
            return False
        return self._vad.is_speech(frame.tobytes(), SAMPLE_RATE_HZ) and (
            energy >= floor + self.config.energy_margin_db
        )

    def _frame(self, frame: np.ndarray) -> list[Utterance]:
        cfg = self.config
        energy = frame_energy_db(frame)
        voiced = self._is_voiced(frame, energy)
        self._t += FRAME_MS / 1000
        if self._collected is not None:
            self._collected.append(frame)
            self._energies.append(energy)
            self._voiced += voiced
            self._silent_run = 0 if voiced else self._silent_run + 1
            if voiced:
                self._draft = None
            long = len(self._collected) >= _frames(cfg.max_utterance_s * 1000)
            if cfg.mode == "push":
                return self._close() if long else []
            if long:
                return self._close()
            if self._silent_run >= _frames(cfg.end_silence_ms):
                if self._voiced >= _frames(cfg.min_voiced_ms):
                    return self._close()
                return self._drop()
            if (
                self._on_draft is not None
                and self._silent_run == _frames(cfg.trailing_silence_ms)
                and self._voiced >= _frames(cfg.min_voiced_ms)
            ):
                speech = self._speech_of(np.concatenate(self._collected))
                if speech is not None:
                    self._draft = self._utterance(speech)
                    self._on_draft(self._draft)
            return []
        self._ring.append((frame, energy))
        self._window.append(voiced)
        opening_voiced = sum(self._window)
        if cfg.mode == "continuous" and opening_voiced >= _frames(cfg.start_voiced_ms):
            self._open()  # clears the window, so its voiced frames are counted first
            self._voiced = opening_voiced
        return []

    def _open(self) -> None:
        self._collected = [frame for frame, _ in self._ring]
        self._energies = [energy for _, energy in self._ring]
        self._start_s = self._t - len(self._collected) * FRAME_MS / 1000
        self._ring.clear()
        self._window.clear()
        self._voiced = 0
        self._silent_run = 0
        self._checked = None
        self._open_floor_db = self._input_floor_db()

    def _snr_db(self) -> float | None:
        """The utterance's speech level over the input's noise floor (None: no floor known).

        The floor is the input's, before noise suppression, so the figure says how noisy the
        room is, not how well RNNoise cleaned it; and it is the lower of the floor when the
        utterance opened and when it closed, so speech from the first sample of a stream (no
        background heard yet) is not taken for the background. The frames' energies are the ones
        the voice detector measured as they came in."""
        floor = min(self._open_floor_db, self._input_floor_db())
        if not self._energies or floor <= SILENCE_DB:
            return None
        return float(np.percentile(self._energies, SPEECH_LEVEL_PERCENTILE)) - floor

    def _input_floor_db(self) -> float:
        return self._denoiser.noise_floor_db if self._denoiser is not None else self._floor.level

    def _speech_of(self, samples: np.ndarray) -> np.ndarray | None:
        """None if Silero VAD hears less than ``min_speech_ms`` of speech in ``samples``; else
        ``samples`` with what it hears as no speech turned down to ``non_speech_gain``."""
        if self._speech is None:
            return samples
        if self._checked is None or self._checked[0] != len(samples):
            probabilities = self._speech.probabilities(samples)
            heard_ms = speech_ms(probabilities, self._speech.window_ms)
            kept = None
            if heard_ms >= self.config.min_speech_ms:
                kept = self._speech.quiet_non_speech(
                    samples, probabilities, self.config.non_speech_gain
                )
            else:
                _LOGGER.debug("%.0f ms of speech in %d voiced frames: not speech", heard_ms,
                              self._voiced)  # fmt: skip
            self._checked = (len(samples), kept)
        return self._checked[1]

    def _drop(self) -> list[Utterance]:
        _LOGGER.debug("dropped an utterance of %d voiced frames", self._voiced)
        self._collected = None
        self._draft = None
        return []

    def _close(self) -> list[Utterance]:
        if self._collected is None:
            return []
        if self.config.mode == "continuous":
            extra = self._silent_run - _frames(self.config.trailing_silence_ms)
            if extra > 0:  # (a partial frame left at the end of a stream goes with them)
                keep = len(self._energies) - extra
                del self._collected[keep:], self._energies[keep:]
        draft, self._draft = self._draft, None
        if draft is not None and len(draft.samples) == sum(len(f) for f in self._collected):
            samples = draft.samples  # the very array the draft was decoded from
        else:
            heard = np.concatenate(self._collected) if self._collected else np.zeros(0, np.int16)
            samples = self._speech_of(heard)  # (push mode: no check, the samples as they are)
            if samples is None:
                return self._drop()
        utt = self._utterance(samples)
        self._collected = None
        _LOGGER.debug("utterance %.2f..%.2f s", utt.start_s, utt.end_s)
        return [utt]

    def _utterance(self, samples: np.ndarray) -> Utterance:
        """The open utterance with these samples, closed now."""
        start = max(0.0, self._start_s)
        return Utterance(
            samples=samples,
            start_s=start,
            end_s=start + len(samples) / SAMPLE_RATE_HZ,
            source=self._source,
            path=self._path,
            end_of_speech_at=self._clock() if self._captured_at is None else self._captured_at,
            snr_db=self._snr_db(),
            raw=None
            if self._denoiser is None
            else self._raw.span(round(start * SAMPLE_RATE_HZ), len(samples)),
        )


class _RawHistory:
    """The last ``capacity`` samples of the input, addressed by their index in the stream."""

    def __init__(self, capacity: int):
        self._capacity = capacity
        self._buf = np.zeros(0, np.int16)
        self._first = 0
        """Stream index of ``_buf[0]``."""

    def add(self, samples: np.ndarray) -> None:
        self._buf = np.concatenate([self._buf, samples])
        if len(self._buf) > 2 * self._capacity:  # trim now and then, not on every block
            cut = len(self._buf) - self._capacity
            self._buf = self._buf[cut:]
            self._first += cut

    def span(self, start: int, n: int) -> np.ndarray:
        """``n`` samples from stream index ``start``; zeros where the history does not reach."""
        out = np.zeros(n, np.int16)
        lo, hi = max(start, self._first), min(start + n, self._first + len(self._buf))
        if hi > lo:
            out[lo - start : hi - start] = self._buf[lo - self._first : hi - self._first]
        return out
