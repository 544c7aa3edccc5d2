"""Frame energies and the running noise floor, shared by the endpointer and the denoiser.

Both ask the same question of the stream, "how loud is it when nobody speaks?", and answer it
the same way: the 10th percentile of the frame energies over the last few seconds, which
follows a fan switched on or off but not the speech over it.
"""

from __future__ import annotations

from collections import deque

import numpy as np

SILENCE_DB = -100.0
"""What ``frame_energy_db`` gives digital silence, and the floor before there is history."""
MAX_NOISE_OUT_DBFS = -50.0
"""The room's noise is raised to at most this level (WebRTC AGC2's ``max_output_noise_level``)."""
MAX_GAIN_DB = 15.0
"""The most a quiet microphone is raised (WebRTC AGC2's initial adaptive gain)."""


def frame_energy_db(frame: np.ndarray) -> float:
    """Mean power of an int16 frame in dB relative to full scale (silence is -100)."""
    power = float(np.mean(frame.astype(np.float64) ** 2)) / (32768.0**2)
    return 10.0 * np.log10(max(power, 1e-10))


def raised(frame: np.ndarray, floor_db: float) -> np.ndarray:
    """``frame`` made louder for the voice detector when the microphone is quiet.

    A digital gain in the manner of WebRTC's AGC2: it lifts the room's noise to at most
    ``MAX_NOISE_OUT_DBFS``, by at most ``MAX_GAIN_DB``, never lowers, and never clips (a louder
    frame gets less). Silero VAD is trained to ignore faint background voices, so a person
    speaking softly into a quiet microphone (a real Speech Commands "right" peaks at -45 dBFS)
    is otherwise not heard as speech at all; the recognizer still hears the audio as it is.
    """
    gain_db = min(MAX_GAIN_DB, MAX_NOISE_OUT_DBFS - floor_db)
    if gain_db <= 0.0 or not len(frame):
        return frame  # a room loud enough already: the common case costs nothing
    peak = int(np.max(np.abs(frame.astype(np.int32))))
    if peak:
        gain_db = min(gain_db, 20.0 * np.log10(32767.0 / peak))
    if gain_db <= 0.0:
        return frame
    return np.round(frame * 10.0 ** (gain_db / 20.0)).astype(np.int16)


class NoiseFloor:
    """The 10th percentile of the energies of the last ``frames`` frames.

    Args:
        frames: how many frames of history (the window's length over the frame length).
        min_frames: below this many, ``level`` is ``SILENCE_DB`` (too little to tell).
    """

    def __init__(self, frames: int, *, min_frames: int = 1) -> None:
        self._energies: deque[float] = deque(maxlen=frames)
        self._min_frames = min_frames

    def add(self, energy_db: float) -> None:
        """Record one frame's energy."""
        self._energies.append(energy_db)

    @property
    def level(self) -> float:
        """The floor in dBFS, from the frames recorded so far."""
        if len(self._energies) < self._min_frames:
            return SILENCE_DB
        return float(np.percentile(self._energies, 10))
