"""The endpointer on audio with pauses, clipped starts, long silences and background noise."""

from __future__ import annotations

import numpy as np
import pytest

from assistant.paths import FIXTURES_DIR
from assistant.speech.endpoint import Endpointer, EndpointerConfig
from assistant.speech.sources import blocks_of, file_utterances, read_audio
from assistant.speech.types import SAMPLE_RATE_HZ, AudioBlock


def fixture_path(stem: str):
    return FIXTURES_DIR / f"{stem}.flac"


def _utts(stem: str, **cfg):
    return list(file_utterances(fixture_path(stem), config=EndpointerConfig(**cfg)))


def test_a_long_pause_splits_two_commands():
    utts = _utts("vad-pause")
    assert len(utts) == 2
    gap = utts[1].start_s - utts[0].end_s
    assert gap > 0.3, "the two utterances overlap"
    # Each holds one command's worth of speech: ~1 s, not the whole 5 s file.
    assert all(0.6 < u.duration_s < 2.5 for u in utts)


def test_a_clipped_start_is_kept_from_the_first_sample():
    (utt,) = _utts("vad-clipped-start")
    assert utt.start_s == pytest.approx(0.0, abs=0.01)


def test_long_silences_are_cut_away():
    (utt,) = _utts("vad-long-silence")
    # Speech starts after 5 s of silence; the utterance begins within the pre-roll of it.
    assert 4.4 < utt.start_s < 5.0
    assert utt.duration_s < 3.0


def test_steady_background_noise_does_not_hold_the_utterance_open():
    (utt,) = _utts("vad-noise-10db")
    assert 1.2 < utt.start_s < 2.1, "speech starts at 2 s in pink noise"
    assert utt.duration_s < 3.0, "the noise after the command must not extend it"


@pytest.mark.parametrize("stem", ["noise-silence-digital", "noise-silence-room", "noise-hum-only",
                                  "noise-white-only", "noise-pink-only"])  # fmt: skip
def test_silence_and_steady_noise_give_no_utterance(stem):
    assert _utts(stem) == []


def test_every_command_fixture_gives_exactly_one_utterance(replayed):
    """All noise types and levels: the endpointer finds the one command in each clip (the
    utterances of the full replay, one ``Heard`` each, denoiser included)."""
    counts = {}
    for r in replayed:
        if r.entry["category"] in ("command", "meta"):
            counts[r.entry["file"]] = len(r.heard)
    wrong = {f: n for f, n in counts.items() if n != 1}
    # Measured: at 5 dB SNR a few clips split at a soft word or swallow a noise burst.
    assert len(wrong) <= 0.05 * len(counts), wrong


def test_max_length_closes_an_endless_utterance():
    rng = np.random.default_rng(3)
    speech = read_audio(fixture_path("non-001-clean"))
    long = np.tile(speech, 6)  # continuous speech, ~15 s
    cfg = EndpointerConfig(max_utterance_s=3.0)
    ep = Endpointer(cfg, source="file")
    out = []
    for b in blocks_of(long):
        out.extend(ep.feed(b))
    out.extend(ep.flush())
    assert len(out) >= 3
    assert all(u.duration_s <= 3.0 + 0.05 for u in out)
    del rng


def test_short_clicks_are_dropped():
    x = np.zeros(SAMPLE_RATE_HZ * 2, np.int16)
    x[16000:16160] = 20000  # a 10 ms click
    ep = Endpointer(EndpointerConfig(), source="file")
    out = [u for b in blocks_of(x) for u in ep.feed(b)] + ep.flush()
    assert out == []


def _run_flags(monkeypatch, flags, **cfg):
    """Utterances and drafts of an endpointer whose voice detector answers ``flags`` (on
    silent audio, so without Silero's check, which would find no speech in it)."""
    drafts = []
    config = EndpointerConfig(**{"min_speech_ms": 0, **cfg})
    ep = Endpointer(config, source="file", on_draft=drafts.append)
    it = iter(flags)
    monkeypatch.setattr(ep, "_is_voiced", lambda frame, energy: next(it))
    out = [u for b in blocks_of(np.zeros(len(flags) * 480, np.int16)) for u in ep.feed(b)]
    return out, drafts


def test_the_voiced_frames_that_open_an_utterance_count_toward_its_minimum(monkeypatch):
    # A short word ("no", "stop"): 9 voiced frames (270 ms) in all. Five of them open the
    # utterance; all nine count against min_voiced_ms (210 ms), so it is kept, not dropped.
    out, _ = _run_flags(monkeypatch, [False] * 10 + [True] * 9 + [False] * 30)
    assert len(out) == 1
    out, _ = _run_flags(monkeypatch, [False] * 10 + [True] * 6 + [False] * 30)  # 180 ms: dropped
    assert out == []


def test_push_to_talk_takes_everything_between_press_and_release():
    samples = read_audio(fixture_path("vad-long-silence"))
    ep = Endpointer(EndpointerConfig(mode="push", pre_roll_ms=300), source="microphone")
    blocks = list(blocks_of(samples))
    out = []
    for i, b in enumerate(blocks):
        if i == 100:  # 3.0 s
            ep.press()
        out.extend(ep.feed(b))
        if i == 250:  # 7.5 s
            out.extend(ep.release())
    assert len(out) == 1
    utt = out[0]
    assert utt.start_s == pytest.approx(3.0 - 0.3 - 0.3, abs=0.05)  # press minus the pre-roll
    assert utt.end_s == pytest.approx(7.53, abs=0.05)
    assert ep.flush() == []


def test_blocks_of_any_size_give_the_same_utterances():
    samples = read_audio(fixture_path("vad-pause"))
    ep = Endpointer(EndpointerConfig(), source="file")
    odd = [AudioBlock(samples[i : i + 777], SAMPLE_RATE_HZ, i / SAMPLE_RATE_HZ)
           for i in range(0, len(samples), 777)]  # fmt: skip
    a = [u for b in odd for u in ep.feed(b)] + ep.flush()
    b = list(file_utterances(fixture_path("vad-pause")))
    assert [(round(u.start_s, 2), round(u.end_s, 2)) for u in a] == [
        (round(u.start_s, 2), round(u.end_s, 2)) for u in b
    ]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"mode": "talk"}, "mode"), ({"aggressiveness": 4}, "aggressiveness"),
     ({"start_voiced_ms": 500, "start_window_ms": 300}, "start_voiced_ms")],
)  # fmt: skip
def test_config_is_validated(kwargs, match):
    with pytest.raises(ValueError, match=match):
        EndpointerConfig(**kwargs)


def _estimates(entries, **cfg) -> list[float]:
    out = []
    for e in entries:
        out += [u.snr_db for u in _utts(e["file"].removesuffix(".flac"), **cfg)]
    return out


def test_the_snr_estimate_follows_the_mixed_in_noise_level():
    """``Utterance.snr_db`` (loudest tenth of the utterance over the input's noise floor) rises
    about as the fixtures' mixing SNR does, with or without RNNoise in front."""
    from assistant.speech.evaluate import load_manifest

    pink = [e for e in load_manifest() if e.get("split") == "natural" and e.get("noise") == "pink"
            and e["category"] == "command"]  # fmt: skip
    by_level = {snr: [e for e in pink if e["snr_db"] == snr][:6] for snr in (5, 10, 20)}
    median = {snr: float(np.median(_estimates(es))) for snr, es in by_level.items()}
    assert median[5] < median[10] < median[20]
    assert 6.0 < median[20] - median[10] < 14.0
    assert 8.0 < median[10] < 20.0
    raw = float(np.median(_estimates(by_level[10], denoise=False)))
    assert raw == pytest.approx(median[10], abs=2.0), "the floor is the input's, not RNNoise's"


def test_no_snr_estimate_without_a_background():
    (utt,) = _utts("vad-long-silence")  # digital silence around the command
    assert utt.snr_db is None


@pytest.mark.parametrize("keep_ms", [150, 330, 500])
def test_an_utterance_keeps_trailing_silence_ms_of_its_closing_silence(monkeypatch, keep_ms):
    # 10 silent frames (all in the pre-roll), 20 voiced, then silence: the utterance closes
    # after 17 silent frames (500 ms) and keeps round(keep_ms / 30) of them.
    out, _ = _run_flags(monkeypatch, [False] * 10 + [True] * 20 + [False] * 30,
                        trailing_silence_ms=keep_ms)  # fmt: skip
    assert len(out) == 1
    assert len(out[0].samples) == (30 + round(keep_ms / 30)) * 480


def test_the_draft_is_the_utterance_that_closes(monkeypatch):
    out, drafts = _run_flags(monkeypatch, [False] * 10 + [True] * 20 + [False] * 30,
                             trailing_silence_ms=330)  # fmt: skip
    assert len(out) == 1 and len(drafts) == 1
    assert drafts[0].samples is out[0].samples, "the draft decoded is the audio closed"
    assert (drafts[0].start_s, drafts[0].end_s) == (out[0].start_s, out[0].end_s)


def test_speech_resuming_after_a_draft_closes_a_longer_utterance(monkeypatch):
    # A 420 ms pause inside a command: long enough for a draft (330 ms), too short to close.
    flags = [False] * 10 + [True] * 20 + [False] * 14 + [True] * 10 + [False] * 30
    out, drafts = _run_flags(monkeypatch, flags, trailing_silence_ms=330)
    assert len(out) == 1 and len(drafts) == 2
    assert out[0].samples is drafts[1].samples
    assert len(out[0].samples) > len(drafts[0].samples)


def test_no_draft_when_the_whole_closing_silence_is_kept(monkeypatch):
    out, drafts = _run_flags(monkeypatch, [False] * 10 + [True] * 20 + [False] * 30,
                             trailing_silence_ms=500)  # fmt: skip
    assert len(out) == 1 and drafts == []


def test_end_of_speech_is_when_the_closing_audio_was_captured(monkeypatch):
    """A live block says when it was captured; the latency clock starts there, not when the
    endpointer (perhaps busy) got to it."""
    flags = iter([False] * 10 + [True] * 20 + [False] * 30)
    config = EndpointerConfig(min_speech_ms=0)  # silent audio: no Silero check (_run_flags)
    ep = Endpointer(config, source="microphone", clock=lambda: 1e9)
    monkeypatch.setattr(ep, "_is_voiced", lambda frame, energy: next(flags))
    out = []
    for i in range(60):
        block = AudioBlock(np.zeros(480, np.int16), SAMPLE_RATE_HZ, i * 0.03, 100.0 + i * 0.03)
        out += [(i, u) for u in ep.feed(block)]
    ((i, utt),) = out
    assert utt.end_of_speech_at == pytest.approx(100.0 + i * 0.03)


def test_trailing_silence_cannot_exceed_the_closing_silence():
    with pytest.raises(ValueError, match="trailing_silence_ms"):
        EndpointerConfig(end_silence_ms=300, trailing_silence_ms=400)


def test_the_input_before_the_denoiser_is_kept_with_each_utterance_late_in_a_long_stream():
    """``Utterance.raw`` is the same stretch of the input, after the history has been trimmed."""
    from assistant.speech.sources import endpoint_blocks

    noise = read_audio(fixture_path("noise-pink-only"))
    command = read_audio(fixture_path("nat-011-0-pink-20db"))
    stream = np.concatenate([np.tile(noise, 1 + 25 * SAMPLE_RATE_HZ // len(noise)), command])
    *_, utt = endpoint_blocks(blocks_of(stream), source="file", config=EndpointerConfig())
    assert utt.start_s > 24.0
    start = round(utt.start_s * SAMPLE_RATE_HZ)
    assert np.array_equal(utt.raw, stream[start : start + len(utt.samples)])
    assert not np.array_equal(utt.raw, utt.samples), "samples are the denoised stream"
