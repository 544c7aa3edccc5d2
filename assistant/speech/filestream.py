"""A file that behaves like a sound card: sounddevice's ``InputStream`` interface over a WAV.

``open_microphone(stream_factory=file_stream_factory(path))`` then runs the real microphone path
— callback on another thread, queue, resampling, endpointer — with no sound card. ``realtime``
paces the blocks at the audio's own speed times ``speed`` (a live demo, or a push-to-talk test);
by default they come as fast as the thread can read them.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from assistant.speech.sources import read_audio
from assistant.speech.types import SAMPLE_RATE_HZ


class FileInputStream:
    """Plays a file into ``callback(indata, frames, time, status)`` from a thread.

    Accepts sounddevice's keyword arguments; ``samplerate`` other than 16 kHz is honoured by
    resampling the file to it first (to exercise the resampling path).
    """

    def __init__(
        self,
        path: Path | str,
        *,
        samplerate: float,
        channels: int = 1,
        dtype: str = "int16",
        blocksize: int = 480,
        device: Any = None,
        callback: Callable[..., None],
        finished_callback: Callable[[], None] | None = None,
        realtime: bool = False,
        speed: float = 1.0,
    ):
        samples = read_audio(path)
        if int(samplerate) != SAMPLE_RATE_HZ:
            import soxr

            samples = np.round(
                soxr.resample(samples.astype(np.float32), SAMPLE_RATE_HZ, int(samplerate))
            ).astype(np.int16)
        self._samples = np.repeat(samples[:, None], channels, axis=1)
        self.samplerate = float(samplerate)
        self.blocksize = blocksize or 480
        self._callback = callback
        self._finished = finished_callback
        self._realtime = realtime
        self._speed = speed
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.active = False

    def start(self) -> None:
        self.active = True
        self._thread = threading.Thread(target=self._run, name="file-input-stream", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        t0 = time.monotonic()
        n = len(self._samples)
        for i in range(0, n, self.blocksize):
            if self._stop.is_set():
                break
            block = self._samples[i : i + self.blocksize]
            if self._realtime:  # a sound card delivers a block once its last sample is in
                delay = t0 + (i + len(block)) / self.samplerate / self._speed - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            self._callback(block, len(block), None, None)
        self.active = False
        if self._finished is not None:
            self._finished()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5)
        self.active = False

    def close(self) -> None:
        self.stop()

    def __enter__(self) -> FileInputStream:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def file_stream_factory(
    path: Path | str, *, realtime: bool = False, samplerate: int | None = None, speed: float = 1.0
):
    """A ``stream_factory`` for ``open_microphone`` that plays ``path`` (maybe resampled)."""

    def factory(**kwargs: Any) -> FileInputStream:
        if samplerate is not None:
            kwargs["samplerate"] = samplerate
            kwargs["blocksize"] = samplerate * 30 // 1000
        return FileInputStream(path, realtime=realtime, speed=speed, **kwargs)

    return factory
