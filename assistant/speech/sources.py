"""Audio from files and stdin, as 16 kHz mono int16 blocks and endpointed utterances.

Any rate and channel count soundfile can read (WAV, FLAC, OGG...) is mixed down to mono and
resampled with soxr, so a replayed file goes through exactly the path the microphone does. A file
that is missing, empty, corrupt or not audio raises ``AudioFormatError`` naming the file and what
is wrong; nothing else is affected.
"""

from __future__ import annotations

import logging
import time
from collections import deque
from collections.abc import Iterator
from pathlib import Path
from typing import BinaryIO

import numpy as np

from assistant.errors import AudioFormatError
from assistant.speech.endpoint import EndpointerConfig, utterances
from assistant.speech.types import SAMPLE_RATE_HZ, AudioBlock, Utterance

_LOGGER = logging.getLogger(__name__)

BLOCK_MS = 30
"""Milliseconds per block from a file or a pipe, as the microphone delivers them."""

MAX_FILE_S = 600.0
"""Seconds: longer files are refused rather than read whole into memory."""


def to_int16(samples: np.ndarray) -> np.ndarray:
    """Float samples in -1..1 to int16, clipping instead of wrapping around."""
    return np.clip(np.round(samples * 32767.0), -32768, 32767).astype(np.int16)


def convert(samples: np.ndarray, rate_hz: int) -> np.ndarray:
    """Mix ``samples`` (frames x channels, or 1-D) down to mono and resample to 16 kHz int16."""
    data = np.asarray(samples)
    if data.dtype == np.int16:
        data = data.astype(np.float32) / 32768.0
    data = data.astype(np.float32, copy=False)
    if data.ndim == 2:
        data = data.mean(axis=1)
    if rate_hz != SAMPLE_RATE_HZ and len(data):
        import soxr

        data = soxr.resample(data, rate_hz, SAMPLE_RATE_HZ, quality="HQ")
    return to_int16(data)


def read_audio(path: Path | str) -> np.ndarray:
    """Read a whole audio file as 16 kHz mono int16.

    Raises:
        AudioFormatError: the file is missing, unreadable, empty, not audio, or too long.
    """
    import soundfile as sf

    path = Path(path)
    if path.is_dir():
        raise AudioFormatError(f"{str(path)!r} is a folder; give an audio file in it")
    if not path.is_file():
        raise AudioFormatError(f"{str(path)!r}: no such file")
    try:
        info = sf.info(str(path))
    except (sf.LibsndfileError, RuntimeError, OSError) as e:
        raise AudioFormatError(f"{str(path)!r}: not a readable audio file ({e})") from e
    if info.frames <= 0 or info.samplerate <= 0:
        raise AudioFormatError(f"{str(path)!r}: the audio is empty (0 samples)")
    if info.frames / info.samplerate > MAX_FILE_S:
        raise AudioFormatError(
            f"{str(path)!r}: {info.frames / info.samplerate:.0f} s is longer than the "
            f"{MAX_FILE_S:.0f} s a replay accepts; cut it first"
        )
    try:
        data, rate = sf.read(str(path), dtype="float32", always_2d=True)
    except (sf.LibsndfileError, RuntimeError, OSError, ValueError) as e:
        raise AudioFormatError(f"{str(path)!r}: the audio data is corrupt ({e})") from e
    if len(data) == 0:
        raise AudioFormatError(f"{str(path)!r}: the audio is empty (0 samples)")
    if not np.all(np.isfinite(data)):
        raise AudioFormatError(f"{str(path)!r}: the audio holds non-finite samples")
    return convert(data, rate)


class CaptureClock:
    """When a live stream's audio was captured, from when its blocks arrived.

    A block reaches the endpointer late whenever Python is busy elsewhere (a decode holds the
    interpreter lock), so its arrival time would make the audio look more recent than it is, and
    a latency measured from it look shorter. A sound card delivers at a steady rate, so stream
    time plus the *smallest* recent offset (arrival minus stream time) is when the audio was
    captured; taking it over a window (``window_s``) follows a sound card clock that drifts
    against the system's.
    """

    def __init__(self, window_s: float = 10.0):
        self.window_s = window_s
        self._offsets: deque[tuple[float, float]] = deque()
        """(stream time, offset), offsets increasing: the window's minimum comes first."""

    def captured_at(self, stream_s: float, arrived_at: float | None = None) -> float:
        """``time.monotonic()`` of the capture of stream second ``stream_s``, which arrived at
        ``arrived_at`` (default: now)."""
        offset = (time.monotonic() if arrived_at is None else arrived_at) - stream_s
        while self._offsets and self._offsets[-1][1] >= offset:
            self._offsets.pop()
        self._offsets.append((stream_s, offset))
        while self._offsets[0][0] < stream_s - self.window_s:
            self._offsets.popleft()
        return stream_s + self._offsets[0][1]


def blocks_of(samples: np.ndarray, *, block_ms: int = BLOCK_MS) -> Iterator[AudioBlock]:
    """Cut 16 kHz int16 ``samples`` into consecutive blocks (the last one may be shorter)."""
    step = SAMPLE_RATE_HZ * block_ms // 1000
    for i in range(0, len(samples), step):
        yield AudioBlock(samples[i : i + step], SAMPLE_RATE_HZ, i / SAMPLE_RATE_HZ)


def file_blocks(path: Path | str, *, block_ms: int = BLOCK_MS) -> Iterator[AudioBlock]:
    """The blocks of a file, read and converted up front (so a bad file fails before any block)."""
    return blocks_of(read_audio(path), block_ms=block_ms)


def file_utterances(
    path: Path | str, *, config: EndpointerConfig | None = None, whole: bool = False
) -> Iterator[Utterance]:
    """The utterances of an audio file, split by the endpointer (no recognizer involved).

    Args:
        path: any file soundfile reads, at any rate and channel count.
        config: endpointer parameters (defaults: ``EndpointerConfig()``).
        whole: yield the whole file as one utterance instead (a push-to-talk recording).

    Raises:
        AudioFormatError: the file is missing, empty, corrupt or not audio (raised at the call,
            before any utterance is yielded).
    """
    samples = read_audio(path)
    if whole:
        end = len(samples) / SAMPLE_RATE_HZ
        return iter([Utterance(samples, 0.0, end, "file", str(path), time.monotonic())])
    return utterances(blocks_of(samples), config=config, source="file", path=str(path))


def pcm_blocks(
    stream: BinaryIO, *, rate_hz: int = SAMPLE_RATE_HZ, channels: int = 1, block_ms: int = BLOCK_MS
) -> Iterator[AudioBlock]:
    """Blocks from raw signed 16-bit little-endian PCM (``arecord -f S16_LE``, ``sox -t raw``).

    Other rates and channel counts are converted block by block with a streaming resampler. Each
    block says when it was captured (``CaptureClock``), as if the stream were live: a pipe from
    ``arecord`` is.
    """
    if rate_hz <= 0 or channels <= 0:
        raise AudioFormatError(
            f"raw PCM needs a positive rate and channel count: {rate_hz=}, {channels=}"
        )
    frame_bytes = 2 * channels
    chunk = max(1, rate_hz * block_ms // 1000) * frame_bytes
    resampler = None
    if rate_hz != SAMPLE_RATE_HZ:
        import soxr

        resampler = soxr.ResampleStream(rate_hz, SAMPLE_RATE_HZ, 1, dtype="float32")
    t = 0.0
    read_s = 0.0  # seconds of input read so far
    clock = CaptureClock()
    pending = b""
    while True:
        data = stream.read(chunk)
        if not data:
            break
        data = pending + data
        usable = len(data) - len(data) % frame_bytes
        data, pending = data[:usable], data[usable:]
        if not data:
            continue
        frames = np.frombuffer(data, dtype="<i2").reshape(-1, channels)
        read_s += len(frames) / rate_hz
        captured_at = clock.captured_at(read_s)
        mono = frames.astype(np.float32).mean(axis=1) / 32768.0
        if resampler is not None:
            mono = resampler.resample_chunk(mono)
        block = to_int16(mono)
        yield AudioBlock(block, SAMPLE_RATE_HZ, t, captured_at)
        t += len(block) / SAMPLE_RATE_HZ
    if resampler is not None:
        tail = to_int16(resampler.resample_chunk(np.zeros(0, np.float32), last=True))
        if len(tail):
            yield AudioBlock(tail, SAMPLE_RATE_HZ, t)


def save_utterance(utterance: Utterance, folder: Path | str, stem: str) -> Path:
    """Write an utterance as 16 kHz mono 16-bit WAV ``folder/stem.wav`` (recording is on).

    The session log's ``audio`` field then names this file: ``dataclasses.replace(heard,
    audio=str(path))`` before ``Heard.to_dict()``.
    """
    import soundfile as sf

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{stem}.wav"
    sf.write(path, utterance.samples, SAMPLE_RATE_HZ, subtype="PCM_16")
    return path
