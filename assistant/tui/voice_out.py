"""Spoken replies through espeak-ng: announcements, refusals, "I didn't catch that".

Why a process per sentence: espeak-ng plays to the sound card itself, so nothing here touches
audio; a sentence can be cut short (a stop) by ending its process. ``speaking`` is set while a
sentence plays, which the voice feed reads to ignore the assistant's own voice.
"""

from __future__ import annotations

import logging
import queue
import shutil
import subprocess
import threading
import time

_LOGGER = logging.getLogger(__name__)

SPOKEN_KEYS: frozenset[str] = frozenset(
    {
        "announce_autonomous",
        "offer_autonomous",
        "refused",
        "rejected",
        "halted",
        "stopped",
        "grasped",
        "busy",
        "declined",
        "rest_cancelled",
    }
)
"""Which of the assistant's messages are spoken (the rest are only shown)."""
WORDS_PER_MINUTE = 175
ECHO_HOLD_S = 1.0
"""An utterance that closes this soon after the assistant stopped speaking may be its own voice
(the endpointer closes an utterance only after a stretch of silence)."""


def sound_output_available() -> bool:
    """Whether the sound system has a device to play on (espeak-ng plays through it and says
    nothing when there is none); True when PortAudio is missing and this cannot be told."""
    try:
        import sounddevice as sd
    except (ImportError, OSError):
        return True
    try:
        return any(d["max_output_channels"] > 0 for d in sd.query_devices())
    except sd.PortAudioError:
        return False


class Speaker:
    """Speaks sentences one after the other on its own thread.

    Args:
        speaking: set while a sentence plays (shared with the voice feed).
        muted: start muted (the ``m`` key toggles).
    """

    def __init__(self, speaking: threading.Event | None = None, *, muted: bool = False):
        self.speaking = speaking or threading.Event()
        self.muted = muted
        self._program = shutil.which("espeak-ng") if sound_output_available() else None
        self._queue: queue.Queue[str | None] = queue.Queue()
        self._process: subprocess.Popen[bytes] | None = None
        self._lock = threading.Lock()
        self._ended_at = -1e9
        self._thread = threading.Thread(target=self._loop, name="espeak-ng", daemon=True)
        if self._program is not None:
            self._thread.start()

    @property
    def available(self) -> bool:
        """espeak-ng is installed and there is a sound output to hear it on."""
        return self._program is not None

    def spoke_recently(self) -> bool:
        """Speaking now, or stopped less than ``ECHO_HOLD_S`` ago."""
        return self.speaking.is_set() or time.monotonic() - self._ended_at < ECHO_HOLD_S

    def say(self, text: str) -> None:
        """Queue a sentence (dropped when muted or without espeak-ng); returns at once."""
        if self._program is not None and not self.muted and text:
            self._queue.put(text)

    def hush(self) -> None:
        """Stop talking now and forget what was queued."""
        while True:
            try:
                self._queue.get_nowait()
            except queue.Empty:
                break
        with self._lock:
            if self._process is not None and self._process.poll() is None:
                self._process.terminate()

    def close(self) -> None:
        self.hush()
        self._queue.put(None)

    def _loop(self) -> None:
        assert self._program is not None
        while True:
            text = self._queue.get()
            if text is None:
                return
            try:
                with self._lock:
                    self._process = subprocess.Popen(
                        [self._program, "-s", str(WORDS_PER_MINUTE), "--", text],
                        stdin=subprocess.DEVNULL,
                        stdout=subprocess.DEVNULL,
                        stderr=subprocess.DEVNULL,
                    )
                self.speaking.set()
                self._process.wait()
            except OSError as e:  # no sound card, a broken install: carry on silently
                _LOGGER.warning("espeak-ng failed: %s", e)
            finally:
                self._ended_at = time.monotonic()
                self.speaking.clear()
