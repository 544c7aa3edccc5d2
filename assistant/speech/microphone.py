"""The microphone: list input devices, pick one by name or index, stream audio from it.

PortAudio is reached through sounddevice, whose import itself fails when the library is missing;
that and "no input device" become ``AudioUnavailable`` with what to install or which device to
pick, and the caller carries on with typed input. The audio callback only copies each block into
a queue (it runs on PortAudio's thread and must never block or log); the thread that iterates
the ``Listening`` gets the blocks, which the speech pipeline endpoints (``pipeline.py``). A
device that cannot record at 16 kHz is opened at its own rate and resampled.

Any object with sounddevice's ``InputStream`` interface can stand in for the sound card (the
``stream_factory`` argument), which is how the tests drive this very path from a file
(``assistant.speech.filestream.FileInputStream``).
"""

from __future__ import annotations

import logging
import queue
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np

from assistant.errors import AudioUnavailable
from assistant.speech.pipeline import PRESS, RELEASE
from assistant.speech.sources import CaptureClock, to_int16
from assistant.speech.types import SAMPLE_RATE_HZ, AudioBlock

_LOGGER = logging.getLogger(__name__)

BLOCK_MS = 30
_STOP = "stop"


@dataclass(frozen=True, slots=True)
class InputDevice:
    """One audio input device as PortAudio reports it."""

    index: int
    name: str
    channels: int
    """Maximum input channels."""
    default_rate_hz: float
    hostapi: str
    is_default: bool

    def describe(self) -> str:
        mark = "*" if self.is_default else " "
        where = f"{self.hostapi}, {self.channels} ch, {self.default_rate_hz:.0f} Hz"
        return f"{mark}{self.index:3d}  {self.name}  ({where})"


def _sounddevice():
    try:
        import sounddevice as sd
    except (OSError, ImportError) as e:
        raise AudioUnavailable(
            "PortAudio library not found; install libportaudio2 (apt-get install libportaudio2) "
            "to use a microphone, or type your commands"
        ) from e
    return sd


def list_input_devices() -> list[InputDevice]:
    """Every device with at least one input channel.

    Raises:
        AudioUnavailable: PortAudio is missing or cannot enumerate devices.
    """
    sd = _sounddevice()
    try:
        devices = sd.query_devices()
        hostapis = sd.query_hostapis()
        default_in = sd.default.device[0]
    except sd.PortAudioError as e:
        raise AudioUnavailable(f"PortAudio cannot list audio devices: {e}") from e
    found = []
    for d in devices:
        if d["max_input_channels"] > 0:
            found.append(
                InputDevice(
                    index=int(d["index"]),
                    name=str(d["name"]),
                    channels=int(d["max_input_channels"]),
                    default_rate_hz=float(d["default_samplerate"]),
                    hostapi=str(hostapis[d["hostapi"]]["name"]),
                    is_default=int(d["index"]) == default_in,
                )
            )
    return found


def resolve_device(device: str | int | None, devices: list[InputDevice]) -> InputDevice:
    """Pick ``device`` (index, exact or partial name, or None for the default) among ``devices``.

    Raises:
        AudioUnavailable: no input device at all, no match, or several matches (listed).
    """
    if not devices:
        raise AudioUnavailable(
            "no input device found; plug in a microphone (or check `grasp-assistant devices`), "
            "or type your commands"
        )
    listing = "; ".join(f"{d.index}: {d.name}" for d in devices)
    if device is None:
        return next((d for d in devices if d.is_default), devices[0])
    if isinstance(device, int) or str(device).strip().isdigit():
        idx = int(device)
        for d in devices:
            if d.index == idx:
                return d
        raise AudioUnavailable(f"no input device with index {idx}; pick one of: {listing}")
    exact = [d for d in devices if d.name.lower() == str(device).lower()]
    matches = exact or [d for d in devices if str(device).lower() in d.name.lower()]
    if len(matches) == 1:
        return matches[0]
    if not matches:
        raise AudioUnavailable(f"no input device matches {device!r}; pick one of: {listing}")
    names = "; ".join(f"{d.index}: {d.name}" for d in matches)
    raise AudioUnavailable(f"{device!r} matches several input devices; pick one of: {names}")


class Listening:
    """Blocks from an open input stream; iterate it, and in push-to-talk call press/release.

    ``press``/``release`` may be called from any thread (a key handler); they are queued with
    the audio, as the ``PRESS``/``RELEASE`` markers, so the endpointer sees them in order.
    """

    def __init__(self, stream: Any, rate_hz: int, q: queue.Queue):
        self._stream = stream
        self._rate = rate_hz
        self._queue = q
        self._t = 0.0
        self._t_in = 0.0
        """Seconds of input the sound card has delivered, at its own rate."""
        self._clock = CaptureClock()
        self.overflows = 0
        """Blocks the sound card reported as lost (input overflow): the CPU fell behind."""
        self._resampler = None
        if rate_hz != SAMPLE_RATE_HZ:
            import soxr

            self._resampler = soxr.ResampleStream(rate_hz, SAMPLE_RATE_HZ, 1, dtype="float32")

    def press(self) -> None:
        """Push-to-talk: start an utterance."""
        self._queue.put((PRESS, None))

    def release(self) -> None:
        """Push-to-talk: end the utterance (it is yielded by the iterator)."""
        self._queue.put((RELEASE, None))

    def stop(self) -> None:
        """End the iteration (from any thread)."""
        self._queue.put((_STOP, None))

    def blocks(self) -> Iterator[AudioBlock | str]:
        """The raw stream: 16 kHz blocks, and the press/release markers in order."""
        while True:
            try:
                kind, data = self._queue.get(timeout=0.1)
            except queue.Empty:
                if not self._stream.active:
                    return
                continue
            if kind == _STOP:
                return
            if kind in (PRESS, RELEASE):
                yield kind
                continue
            if data is None:  # the stream ended
                return
            samples, status, arrived_at = data
            if status:
                self.overflows += 1
                if self.overflows == 1:  # once: it says why words may go missing
                    _LOGGER.warning(
                        "the sound card lost audio (an input overflow: the computer fell "
                        "behind), so words may be missing"
                    )
            self._t_in += len(samples) / self._rate
            captured_at = self._clock.captured_at(self._t_in, arrived_at)
            mono = samples.reshape(len(samples), -1)[:, 0] if samples.ndim > 1 else samples
            if self._resampler is not None:
                mono = to_int16(self._resampler.resample_chunk(mono.astype(np.float32) / 32768.0))
            block = AudioBlock(
                np.ascontiguousarray(mono, dtype=np.int16), SAMPLE_RATE_HZ, self._t, captured_at
            )
            self._t += block.duration_s
            yield block

    def __iter__(self) -> Iterator[AudioBlock | str]:
        return self.blocks()


@contextmanager
def open_microphone(
    device: str | int | None = None,
    *,
    stream_factory: Callable[..., Any] | None = None,
    devices: list[InputDevice] | None = None,
) -> Iterator[Listening]:
    """Open an input device and yield a ``Listening`` (an iterable of blocks and markers).

    Args:
        device: index, (partial) name, or None for the system default input.
        stream_factory: builds the input stream (default ``sounddevice.InputStream``); takes
            sounddevice's keyword arguments.
        devices: the device list to choose from (default: PortAudio's).

    Raises:
        AudioUnavailable: PortAudio missing ("install libportaudio2"), no input device, no or
            several matching devices ("pick one of: ..."), or a device that will not open.
    """
    if stream_factory is None:
        sd = _sounddevice()
        chosen = resolve_device(device, list_input_devices() if devices is None else devices)
        stream_factory = sd.InputStream
        errors: tuple[type[BaseException], ...] = (sd.PortAudioError, ValueError)
        index: int | None = chosen.index
        rates = [SAMPLE_RATE_HZ, int(chosen.default_rate_hz)]
        name = chosen.name
    else:
        errors, index, rates, name = (OSError, ValueError), None, [SAMPLE_RATE_HZ], str(device)
    q: queue.Queue = queue.Queue()

    def callback(indata: np.ndarray, frames: int, time_info: Any, status: Any) -> None:
        q.put(("audio", (indata.copy(), bool(status), time.monotonic())))

    def finished() -> None:
        q.put(("audio", None))

    stream = None
    last: BaseException | None = None
    for rate in dict.fromkeys(rates):
        try:
            stream = stream_factory(
                samplerate=rate,
                channels=1,
                dtype="int16",
                blocksize=rate * BLOCK_MS // 1000,
                device=index,
                callback=callback,
                finished_callback=finished,
            )
            break
        except errors as e:
            last = e
    if stream is None:
        raise AudioUnavailable(f"cannot open input device {name!r}: {last}") from last
    try:
        stream.start()
    except errors as e:
        stream.close()
        raise AudioUnavailable(f"cannot start input device {name!r}: {e}") from e
    rate = int(getattr(stream, "samplerate", rate))
    _LOGGER.info("listening on %s at %d Hz", name, rate)
    try:
        yield Listening(stream, rate, q)
    finally:
        stream.stop()
        stream.close()
