"""RNNoise in front of the endpointer: it removes steady noise, keeps speech, streams exactly."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

from assistant.errors import AudioUnavailable
from assistant.paths import FIXTURES_DIR
from assistant.speech import denoise as denoise_module
from assistant.speech.denoise import Denoiser, denoise
from assistant.speech.sources import file_utterances, read_audio


def _db(x: np.ndarray) -> float:
    return 10 * np.log10(np.mean(np.asarray(x, np.float64) ** 2) + 1e-9)


def test_steady_noise_alone_is_suppressed_by_more_than_10_db():
    noise = read_audio(FIXTURES_DIR / "noise-pink-only.flac")
    out = denoise(noise)
    half = len(noise) // 2  # after RNNoise has settled on the noise
    # Measured 16 dB here: the residual mix (0.15 of the input) caps it near 16.5 dB.
    assert _db(noise[half:]) - _db(out[half:]) > 10.0


def test_clean_speech_keeps_its_level():
    speech = read_audio(FIXTURES_DIR / "nat-000-0-clean.flac")
    out = denoise(speech)
    loud = np.abs(speech.astype(np.float64)) > 0.05 * np.abs(speech).max()
    assert abs(_db(speech[loud]) - _db(out[loud])) < 3.0


def test_the_output_has_the_input_length_and_type():
    x = read_audio(FIXTURES_DIR / "nat-000-0-pink-10db.flac")
    y = denoise(x)
    assert y.dtype == np.int16 and len(y) == len(x)
    assert not np.array_equal(x, y)


def test_a_quiet_recording_goes_through_unchanged():
    # Digital silence around the speech: the noise floor is under the gate, RNNoise stays off.
    x = read_audio(FIXTURES_DIR / "cmd-000-tune-clean.flac")
    d = Denoiser()
    y = np.concatenate([d.process(x), d.flush()])
    assert d.frames_denoised == 0
    np.testing.assert_array_equal(y, x)


def test_noise_turns_rnnoise_on_and_quiet_turns_it_off():
    noise = read_audio(FIXTURES_DIR / "noise-white-only.flac")
    quiet = np.zeros(4 * 16_000, np.int16)
    d = Denoiser()
    d.process(noise)
    assert d.active
    d.process(quiet)
    assert not d.active
    assert d.frames_denoised >= len(noise) // 160 - 1


@pytest.mark.parametrize("block", [1, 160, 317, 480, 4000])
def test_any_block_size_gives_the_same_output(block):
    x = read_audio(FIXTURES_DIR / "nat-000-0-pink-10db.flac")
    whole = denoise(x)
    d = Denoiser()
    parts = [d.process(x[i : i + block]) for i in range(0, len(x), block)] + [d.flush()]
    streamed = np.concatenate(parts)[: len(x)]
    np.testing.assert_array_equal(streamed, whole)


def test_residual_is_validated():
    with pytest.raises(ValueError, match="residual"):
        Denoiser(residual=1.5)


def test_without_rnnoise_the_pipeline_warns_and_carries_on(monkeypatch, caplog, sphinx, parser):
    from assistant.speech.pipeline import SpeechPipeline

    denoise_module.load_rnnoise.cache_clear()
    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "pyrnnoise" else real(name)
    )
    try:
        with pytest.raises(AudioUnavailable, match="pyrnnoise"):
            Denoiser()
        assert "pyrnnoise" in (denoise_module.available() or "")
        with SpeechPipeline(sphinx, parser, denoise=True) as pipeline:
            assert not pipeline.denoising
            assert "no noise suppression" in caplog.text
            assert len(pipeline.hear_file(FIXTURES_DIR / "cmd-000-tune-clean.flac")) == 1
    finally:
        denoise_module.load_rnnoise.cache_clear()


def test_a_whole_utterance_is_denoised_before_pocketsphinx_hears_it():
    (utt,) = file_utterances(FIXTURES_DIR / "nat-001-1-white-10db.flac")
    cleaned = Denoiser().whole(utt.samples)
    # The noise before the words (the pre-roll) is what RNNoise takes away.
    head = 3200
    assert _db(cleaned[:head]) < _db(utt.samples[:head]) - 6.0
