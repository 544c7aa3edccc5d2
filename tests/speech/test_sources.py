"""Audio sources: files at any rate/channel count, raw PCM on stdin, and bad files."""

from __future__ import annotations

import io

import numpy as np
import pytest
import soundfile as sf

from assistant.errors import AudioFormatError
from assistant.paths import FIXTURES_DIR
from assistant.speech.sources import (
    CaptureClock,
    file_utterances,
    pcm_blocks,
    read_audio,
)
from assistant.speech.types import SAMPLE_RATE_HZ


def fixture_path(stem: str):
    return FIXTURES_DIR / f"{stem}.flac"


def _tone(rate: int, seconds: float, freq: float = 440.0) -> np.ndarray:
    t = np.arange(int(rate * seconds)) / rate
    return (0.3 * np.sin(2 * np.pi * freq * t)).astype(np.float32)


@pytest.mark.parametrize(
    ("rate", "channels", "fmt"),
    [(44_100, 2, "WAV"), (8_000, 1, "WAV"), (48_000, 6, "FLAC"), (16_000, 1, "WAV")],
)
def test_any_rate_and_channel_count_becomes_16k_mono(tmp_path, rate, channels, fmt):
    tone = _tone(rate, 0.5)
    data = np.repeat(tone[:, None], channels, axis=1)
    path = tmp_path / f"tone.{fmt.lower()}"
    sf.write(path, data, rate, format=fmt, subtype="PCM_16")
    out = read_audio(path)
    assert out.dtype == np.int16 and out.ndim == 1
    assert abs(len(out) - SAMPLE_RATE_HZ // 2) <= 2
    # The tone survives resampling: its level is about 0.3 full scale.
    assert 0.25 < np.abs(out).max() / 32768 < 0.35


def test_resampled_speech_gives_the_same_command(tmp_path, pipeline):
    """A fixture played back at 44.1 kHz stereo is recognized as the 16 kHz original."""
    src = fixture_path("cmd-011-tune-clean")
    x, _ = sf.read(src, dtype="float32")
    import soxr

    up = soxr.resample(x, SAMPLE_RATE_HZ, 44_100)
    path = tmp_path / "up.wav"
    sf.write(path, np.stack([up, up], axis=1), 44_100, subtype="PCM_16")
    (orig,) = pipeline.hear_file(src)
    (resampled,) = pipeline.hear_file(path)
    assert resampled.parse.kind == orig.parse.kind
    assert resampled.parse.commands == orig.parse.commands


@pytest.mark.parametrize(
    ("content", "match"),
    [
        (b"", "not a readable audio file"),
        (b"this is plainly a text file, not audio\n" * 20, "not a readable audio file"),
        (b"RIFF\x24\x00\x00\x00WAVEfmt " + bytes(range(40)), "not a readable audio file|corrupt"),
    ],
    ids=["empty-file", "text-file", "corrupt-header"],
)
def test_bad_files_raise_a_clear_error_naming_the_file(tmp_path, content, match):
    path = tmp_path / "bad.wav"
    path.write_bytes(content)
    with pytest.raises(AudioFormatError, match=match) as info:
        read_audio(path)
    assert "bad.wav" in str(info.value)


def test_zero_sample_wav_is_empty(tmp_path):
    path = tmp_path / "empty.wav"
    sf.write(path, np.zeros(0, np.float32), 16_000)
    with pytest.raises(AudioFormatError, match="empty"):
        list(file_utterances(path))


def test_missing_file(tmp_path):
    with pytest.raises(AudioFormatError, match="no such file"):
        read_audio(tmp_path / "nope.wav")


def test_truncated_flac_is_corrupt_not_a_crash(tmp_path):
    data = fixture_path("cmd-000-tune-clean").read_bytes()
    path = tmp_path / "cut.flac"
    path.write_bytes(data[: len(data) // 3])
    try:
        out = read_audio(path)
    except AudioFormatError as e:
        assert "cut.flac" in str(e)
    else:  # libsndfile may decode what arrived; then it must be shorter audio, not garbage
        assert 0 < len(out) < len(read_audio(fixture_path("cmd-000-tune-clean")))


def test_raw_pcm_on_stdin_is_endpointed_like_a_file():
    samples = read_audio(fixture_path("vad-pause"))
    from assistant.speech.endpoint import utterances

    blocks = pcm_blocks(io.BytesIO(samples.astype("<i2").tobytes()))
    from_stdin = list(utterances(blocks, source="stdin"))
    from_file = list(file_utterances(fixture_path("vad-pause")))
    assert len(from_stdin) == len(from_file) == 2
    assert all(u.source == "stdin" for u in from_stdin)
    for a, b in zip(from_stdin, from_file, strict=True):
        assert abs(a.start_s - b.start_s) < 0.05 and abs(a.end_s - b.end_s) < 0.05


def test_raw_pcm_at_another_rate_and_odd_chunking_is_converted():
    rate, channels = 8_000, 2
    tone = (_tone(rate, 1.0) * 32767).astype("<i2")
    raw = np.repeat(tone[:, None], channels, axis=1).tobytes()

    class Dribble(io.RawIOBase):
        """Returns at most 333 bytes per read, splitting frames, as a pipe may."""

        def __init__(self, data: bytes):
            self._buf = io.BytesIO(data)

        def read(self, n: int = -1) -> bytes:
            return self._buf.read(min(n, 333) if n > 0 else 333)

    blocks = list(pcm_blocks(Dribble(raw), rate_hz=rate, channels=channels))
    total = sum(len(b.samples) for b in blocks)
    assert abs(total - SAMPLE_RATE_HZ) < 200
    assert all(b.sample_rate_hz == SAMPLE_RATE_HZ for b in blocks)


def test_bad_pcm_parameters():
    with pytest.raises(AudioFormatError, match="positive"):
        list(pcm_blocks(io.BytesIO(b""), rate_hz=0))


def test_capture_clock_sees_through_blocks_that_arrive_late():
    """Blocks held up behind a 200 ms decode arrive in a burst; each is still dated when its
    audio was captured."""
    clock = CaptureClock()
    t0 = 1000.0
    for i in range(1, 11):
        assert clock.captured_at(i * 0.03, t0 + i * 0.03) == pytest.approx(t0 + i * 0.03)
    for i in range(11, 18):  # all arrive at once, 0.2 s after the last one was captured
        assert clock.captured_at(i * 0.03, t0 + 0.53) == pytest.approx(t0 + i * 0.03)


def test_capture_clock_follows_a_sound_card_that_drifts():
    """A card 100 ppm slow against the system clock: after ten minutes the capture time has
    moved with it (within a window's drift), where a fixed offset would be 60 ms off."""
    clock = CaptureClock(window_s=10.0)
    t0, drift = 50.0, 1e-4
    for i in range(1, 20_001):
        s = i * 0.03
        got = clock.captured_at(s, t0 + s * (1 + drift))
    assert got == pytest.approx(t0 + s * (1 + drift), abs=0.002)
