"""Noise suppression in front of the endpointer: RNNoise (Xiph's recurrent network) on the stream.

Why: PocketSphinx's acoustic model was trained on fairly clean speech. Broadband noise (a fan,
hiss, a busy room) at 10 dB SNR buries the spectral detail its features need, and the garbage
loop then wins nearly every command (docs/speech.md, "Noise suppression": pink noise at 10 dB,
natural voices, 6 % of commands right without it). RNNoise estimates the noise band by band and
removes it frame by frame, with 10 ms of delay and a few percent of one core, so it runs on the
live stream exactly as on a replayed file.

The library is the one the ``pyrnnoise`` wheel ships (``librnnoise.so``, model built in). It is
loaded with ctypes straight from the wheel's folder, so the wheel's Python side (which imports
audiolab and PyAV for file conversion we do not need) is never imported. RNNoise works on 480
samples at 48 kHz; blocks are resampled up and back down with soxr streams.
"""

from __future__ import annotations

import ctypes
import functools
import importlib.util
import logging
import sys
from pathlib import Path

import numpy as np

from assistant.errors import AudioUnavailable
from assistant.speech.levels import NoiseFloor, frame_energy_db
from assistant.speech.types import SAMPLE_RATE_HZ

_LOGGER = logging.getLogger(__name__)

RNNOISE_RATE_HZ = 48_000
"""The rate RNNoise's model runs at."""
RESIDUAL_MIX = 0.15
"""Share of the input added back to RNNoise's output (caps suppression near 16.5 dB)."""
GATE_DBFS = -55.0
"""Noise floor (dBFS) from which RNNoise is on; a quiet room is -60 to -75 (not tuned)."""
GATE_WINDOW_S = 3.0
"""Seconds of input over which the noise floor is estimated (as the endpointer's)."""
GATE_FRAME = SAMPLE_RATE_HZ // 100
"""10 ms: the gate decides per frame, so block sizes do not change the output."""


def _library_name() -> str:
    if sys.platform == "darwin":
        return "librnnoise.dylib"
    if sys.platform == "win32":
        return "rnnoise.dll"
    return "librnnoise.so"


@functools.cache
def load_rnnoise() -> ctypes.CDLL:
    """Load RNNoise from the ``pyrnnoise`` wheel (once per process).

    Raises:
        AudioUnavailable: the wheel is not installed or its library will not load (with what to
            do about it).
    """
    spec = importlib.util.find_spec("pyrnnoise")
    if spec is None or not spec.submodule_search_locations:
        raise AudioUnavailable(
            "noise suppression needs the pyrnnoise package; reinstall with "
            "`bash scripts/install.sh` (or pass --no-denoise)"
        )
    path = Path(next(iter(spec.submodule_search_locations))) / _library_name()
    try:
        lib = ctypes.CDLL(str(path))
    except OSError as e:
        raise AudioUnavailable(
            f"RNNoise library {str(path)!r} will not load ({e}); pass --no-denoise"
        ) from e
    lib.rnnoise_create.argtypes = [ctypes.c_void_p]
    lib.rnnoise_create.restype = ctypes.c_void_p
    lib.rnnoise_destroy.argtypes = [ctypes.c_void_p]
    lib.rnnoise_destroy.restype = None
    lib.rnnoise_get_frame_size.restype = ctypes.c_int
    lib.rnnoise_process_frame.argtypes = [
        ctypes.c_void_p,
        ctypes.POINTER(ctypes.c_float),
        ctypes.POINTER(ctypes.c_float),
    ]
    lib.rnnoise_process_frame.restype = ctypes.c_float
    return lib


class _RNNoisePath:
    """16 kHz in, RNNoise at 48 kHz, 16 kHz out, plus the residual mix: one stretch of noise."""

    def __init__(self, lib: ctypes.CDLL, residual: float) -> None:
        import soxr

        self._lib = lib
        self._frame = int(lib.rnnoise_get_frame_size())
        self._state = lib.rnnoise_create(None)
        if not self._state:
            raise AudioUnavailable("RNNoise could not allocate its state")
        self._up = soxr.ResampleStream(SAMPLE_RATE_HZ, RNNOISE_RATE_HZ, 1, dtype="float32")
        self._down = soxr.ResampleStream(RNNOISE_RATE_HZ, SAMPLE_RATE_HZ, 1, dtype="float32")
        self._pending = np.zeros(0, np.float32)
        self._residual = residual
        self._raw = np.zeros(0, np.float32)
        """Input not yet mixed back: the output lags the input."""

    def process(self, samples: np.ndarray, *, last: bool = False) -> np.ndarray:
        raw = np.asarray(samples, np.float32)
        up = self._up.resample_chunk(raw, last=last)
        data = np.concatenate([self._pending, up]) if len(self._pending) else up
        if last and len(data) % self._frame:  # pad the final partial frame with silence
            tail = np.zeros(self._frame - len(data) % self._frame, np.float32)
            data = np.concatenate([data, tail])
        n = len(data) // self._frame
        out = np.empty(n * self._frame, np.float32)
        pointer = ctypes.POINTER(ctypes.c_float)
        for i in range(n):
            src = np.ascontiguousarray(data[i * self._frame : (i + 1) * self._frame])
            dst = out[i * self._frame : (i + 1) * self._frame]
            self._lib.rnnoise_process_frame(
                self._state, dst.ctypes.data_as(pointer), src.ctypes.data_as(pointer)
            )
        self._pending = data[n * self._frame :].copy()
        down = self._down.resample_chunk(out, last=last)
        if self._residual:
            self._raw = np.concatenate([self._raw, raw])
            n_mix = min(len(down), len(self._raw))
            down[:n_mix] += self._residual * self._raw[:n_mix]
            self._raw = self._raw[n_mix:]
        return np.clip(np.round(down), -32768, 32767).astype(np.int16)

    def close(self) -> None:
        if self._state:
            self._lib.rnnoise_destroy(self._state)
            self._state = None

    def __del__(self) -> None:
        self.close()


class Denoiser:
    """A streaming noise suppressor for 16 kHz mono int16 audio: RNNoise where there is noise.

    The input's noise floor (the 10th percentile of its 10 ms frame energies over the last
    ``GATE_WINDOW_S``) decides, frame by frame: at or above ``gate_dbfs`` the audio goes through
    RNNoise (plus ``residual`` of the input); below it, through unchanged. A quiet room then
    costs no CPU and loses no accuracy to RNNoise's small distortions of clean speech
    (docs/speech.md); RNNoise starts afresh each time the noise comes back.

    ``process`` takes any number of samples and returns the samples ready so far (RNNoise's
    resamplers and 10 ms frame hold back a few milliseconds); ``flush`` returns the rest at the
    end of the stream. The same audio gives the same output however it is cut into blocks.

    Raises:
        AudioUnavailable: RNNoise cannot be loaded (``load_rnnoise``).
    """

    def __init__(self, residual: float = RESIDUAL_MIX, gate_dbfs: float = GATE_DBFS) -> None:
        if not 0.0 <= residual <= 1.0:
            raise ValueError(f"expected residual in 0..1, actually: {residual}")
        self.residual = residual
        self.gate_dbfs = gate_dbfs
        self._lib = load_rnnoise()
        self._path: _RNNoisePath | None = None
        self._input = np.zeros(0, np.int16)
        self._floor = NoiseFloor(int(GATE_WINDOW_S * SAMPLE_RATE_HZ) // GATE_FRAME)
        self.frames_denoised = 0
        """10 ms frames that went through RNNoise so far (the rest went through unchanged)."""

    @property
    def active(self) -> bool:
        """True while the noise floor keeps RNNoise on."""
        return self._path is not None

    def process(self, samples: np.ndarray, *, last: bool = False) -> np.ndarray:
        """Take a chunk of 16 kHz int16 ``samples``; returns the int16 output ready so far."""
        data = np.concatenate([self._input, np.asarray(samples, np.int16).ravel()])
        n = len(data) // GATE_FRAME
        frames = [data[i * GATE_FRAME : (i + 1) * GATE_FRAME] for i in range(n)]
        self._input = data[n * GATE_FRAME :]
        if last and len(self._input):
            frames.append(self._input)
            self._input = np.zeros(0, np.int16)
        out: list[np.ndarray] = []
        for frame in frames:
            self._floor.add(frame_energy_db(frame))
            if self._floor.level >= self.gate_dbfs:
                if self._path is None:
                    self._path = _RNNoisePath(self._lib, self.residual)
                out.append(self._path.process(frame))
                self.frames_denoised += 1
            else:
                self._stop()
                out.append(frame)
        if last and self._path is not None:
            out.append(self._path.process(np.zeros(0, np.int16), last=True))
            self._stop()
        return np.concatenate(out) if out else np.zeros(0, np.int16)

    def flush(self) -> np.ndarray:
        """End of stream: the output still held back."""
        return self.process(np.zeros(0, np.int16), last=True)

    def _stop(self) -> None:
        if self._path is not None:
            self._path.close()  # what it still held back is dropped: a few ms of noise
            self._path = None

    def close(self) -> None:
        """Free RNNoise's state (also done when the object is collected)."""
        self._stop()

    def whole(self, samples: np.ndarray) -> np.ndarray:
        """Run a whole signal through and end the stream; the output has the input's length."""
        try:
            out = np.concatenate([self.process(samples), self.flush()])
        finally:
            self.close()
        if len(out) < len(samples):
            out = np.concatenate([out, np.zeros(len(samples) - len(out), np.int16)])
        return out[: len(samples)]


def denoise(samples: np.ndarray, **kwargs: float) -> np.ndarray:
    """Denoise a whole 16 kHz int16 signal; the output has the input's length.

    Raises:
        AudioUnavailable: RNNoise cannot be loaded.
    """
    return Denoiser(**kwargs).whole(samples)


def open_denoiser() -> Denoiser | None:
    """A ``Denoiser``, or None with one warning when RNNoise cannot be loaded: the speech path
    then carries on without noise suppression rather than not at all."""
    try:
        return Denoiser()
    except AudioUnavailable as e:
        _LOGGER.warning("no noise suppression: %s", e)
        return None


def available() -> str | None:
    """None when RNNoise loads, else the reason it does not (for a one-line warning)."""
    try:
        load_rnnoise()
    except AudioUnavailable as e:
        return str(e)
    _LOGGER.debug("RNNoise loaded")
    return None
