"""The endpointer (Silero VAD) on real and synthetic audio: pauses, silences, noise, short words."""

from __future__ import annotations

import numpy as np
import pytest
from people import person

from assistant.paths import FIXTURES_DIR
from assistant.speech.endpoint import (
    Closed,
    Drafted,
    Endpointer,
    EndpointerConfig,
    SpeechStarted,
)
from assistant.speech.levels import MAX_GAIN_DB, raised
from assistant.speech.sources import blocks_of, file_utterances, read_audio
from assistant.speech.types import SAMPLE_RATE_HZ, AudioBlock


def fixture_path(stem: str):
    return FIXTURES_DIR / f"{stem}.flac"


def _utts(stem: str, **cfg):
    return list(file_utterances(fixture_path(stem), config=EndpointerConfig(**cfg)))


def _events(
    samples: np.ndarray, config: EndpointerConfig | None = None, block_ms: int = 30, **options
):
    ep = Endpointer(config, **options)
    out = []
    for b in blocks_of(samples, block_ms=block_ms):
        out += ep.feed(b)
    return out + ep.flush()


def test_a_long_pause_splits_two_commands():
    utts = _utts("vad-pause")
    assert len(utts) == 2
    assert utts[1].start_s - utts[0].end_s > 0.3, "the two utterances overlap"
    assert all(0.6 < u.duration_s < 2.5 for u in utts)


def test_a_clipped_start_is_kept_from_the_first_sample():
    (utt,) = _utts("vad-clipped-start")
    assert utt.start_s == pytest.approx(0.0, abs=0.01)


def test_long_silences_are_cut_away():
    (utt,) = _utts("vad-long-silence")
    assert 4.4 < utt.start_s < 5.0  # speech starts after 5 s; the utterance within its pre-roll
    assert utt.duration_s < 3.0


def test_steady_background_noise_does_not_hold_the_utterance_open():
    (utt,) = _utts("vad-noise-10db")
    assert 1.2 < utt.start_s < 2.1, "speech starts at 2 s in pink noise"
    assert utt.duration_s < 3.0, "the noise after the command must not extend it"


@pytest.mark.parametrize("stem", ["noise-silence-digital", "noise-silence-room", "noise-hum-only",
                                  "noise-white-only", "noise-pink-only", "noise-clap-0",
                                  "noise-cough-0"])  # fmt: skip
def test_silence_noise_claps_and_coughs_give_no_utterance(stem):
    assert _utts(stem) == []


@pytest.mark.parametrize("word", ["up", "stop", "no"])
def test_a_real_persons_short_word_is_one_utterance(word):
    """Issue 15: people's short words ("up" is under 200 ms) were dropped before any recognizer
    heard them."""
    for n in range(2):
        assert len(list(file_utterances(person(word, n)))) == 1, (word, n)


def test_a_person_speaking_softly_into_a_quiet_microphone_is_heard():
    """This real "right" peaks at -45 dBFS over a room at -65: Silero, which is trained to ignore
    faint background voices, scored it under 0.5 until the detector heard it raised."""
    quiet = person("right", 1)
    assert np.abs(read_audio(quiet)).max() < 32768 * 10 ** (-40 / 20)
    (utt,) = file_utterances(quiet)
    assert np.abs(utt.samples).max() < 32768 * 10 ** (-40 / 20), "the recognizer hears it as is"


def test_the_detector_gain_lifts_a_quiet_room_to_the_limit_and_never_clips():
    rng = np.random.default_rng(0)
    quiet = (rng.standard_normal(512) * 32768 * 10 ** (-70 / 20)).astype(np.int16)
    lifted = raised(quiet, floor_db=-70.0)
    assert 20 * np.log10(np.std(lifted) / np.std(quiet)) == pytest.approx(MAX_GAIN_DB, abs=0.2)
    assert np.array_equal(raised(quiet, floor_db=-45.0), quiet), "a room above the limit"
    loud = np.full(512, 20000, np.int16)
    assert np.abs(raised(loud, floor_db=-90.0).astype(np.int32)).max() <= 32767


def test_speech_started_comes_first_then_a_draft_then_the_close():
    samples = np.concatenate([np.zeros(8000, np.int16), read_audio(person("stop")),
                              np.zeros(16000, np.int16)])  # fmt: skip
    events = _events(samples)
    assert [type(e) for e in events] == [SpeechStarted, Drafted, Closed]
    started, drafted, closed = events
    assert started.start_s < closed.utterance.end_s
    assert np.array_equal(drafted.utterance.samples, closed.utterance.samples)


def _speech_only(samples: np.ndarray) -> np.ndarray:
    """``samples`` from where Silero first hears speech to where it last does."""
    from assistant.speech.silero import SPEECH_PROBABILITY, SpeechDetector

    d = SpeechDetector()
    heard = [i for i, p in enumerate(d.probabilities(samples)) if p >= SPEECH_PROBABILITY]
    return samples[max(0, heard[0] - 2) * d.window : (heard[-1] + 1) * d.window]


def test_speech_resuming_after_a_draft_closes_a_longer_utterance():
    word = _speech_only(read_audio(person("left")))
    gap = np.zeros(int(0.35 * SAMPLE_RATE_HZ), np.int16)  # past the draft, short of the close
    events = _events(np.concatenate([word, gap, word, np.zeros(16000, np.int16)]))
    closed = [e.utterance for e in events if isinstance(e, Closed)]
    drafts = [e.utterance for e in events if isinstance(e, Drafted)]
    assert len(closed) == 1 and len(drafts) == 2
    assert len(closed[0].samples) == len(drafts[-1].samples) > len(drafts[0].samples)


def test_a_complete_draft_closes_after_the_settling_silence():
    """A draft the pipeline finds complete closes at ``settle_silence_ms``, as drafted; one it
    does not waits out ``end_silence_ms``."""
    samples = np.concatenate([np.zeros(8000, np.int16), read_audio(person("left")),
                              np.zeros(16000, np.int16)])  # fmt: skip
    cfg = EndpointerConfig()
    silence_after = {}
    for verdict in (True, False):
        asked: list = []
        ep = Endpointer(cfg, complete=lambda draft, v=verdict, a=asked: a.append(draft) or v)
        for b in blocks_of(samples):
            found = [e for e in ep.feed(b) if isinstance(e, Closed)]
            if found:
                (closed,) = found
                silence_after[verdict] = b.t_start_s + b.duration_s - closed.utterance.end_s
                break
        (draft,) = asked
        assert np.array_equal(draft.samples, closed.utterance.samples)
    kept = cfg.trailing_silence_ms / 1000
    assert silence_after[True] == pytest.approx(cfg.settle_silence_ms / 1000 - kept, abs=0.07)
    assert silence_after[False] == pytest.approx(cfg.end_silence_ms / 1000 - kept, abs=0.07)


def test_speech_resuming_before_the_settling_silence_is_not_asked_about():
    word = _speech_only(read_audio(person("left")))
    gap = np.zeros(int(0.18 * SAMPLE_RATE_HZ), np.int16)  # past the draft, short of settling
    asked = []
    events = _events(np.concatenate([word, gap, word, np.zeros(16000, np.int16)]),
                     complete=lambda d: asked.append(d) or True)  # fmt: skip
    (closed,) = [e.utterance for e in events if isinstance(e, Closed)]
    assert len(asked) == 1 and len(closed.samples) == len(asked[0].samples)
    assert closed.duration_s > 2 * len(word) / SAMPLE_RATE_HZ


def test_max_length_closes_an_endless_utterance():
    speech = read_audio(person("down"))
    samples = np.tile(speech, 12)  # 12 s of back-to-back words
    closed = [e for e in _events(samples, EndpointerConfig(max_utterance_s=3.0))
              if isinstance(e, Closed)]  # fmt: skip
    assert len(closed) >= 3 and all(c.utterance.duration_s <= 3.05 for c in closed)


def test_push_to_talk_takes_everything_between_press_and_release():
    samples = read_audio(fixture_path("vad-long-silence"))
    ep = Endpointer(EndpointerConfig(mode="push", pre_roll_ms=300), source="microphone")
    out = []
    for i, b in enumerate(blocks_of(samples)):
        if i == 100:  # 3.0 s
            ep.press()
        out.extend(ep.feed(b))
        if i == 250:  # 7.5 s
            out.extend(ep.release())
    (closed,) = out
    assert closed.utterance.start_s == pytest.approx(3.0 - 0.3, abs=0.07)
    assert closed.utterance.end_s == pytest.approx(7.53, abs=0.07)
    assert ep.flush() == []


@pytest.mark.parametrize("block_ms", [10, 30, 100])
def test_blocks_of_any_size_give_the_same_utterances(block_ms):
    samples = read_audio(fixture_path("vad-pause"))
    want = [e.utterance for e in _events(samples) if isinstance(e, Closed)]
    got = [e.utterance for e in _events(samples, block_ms=block_ms) if isinstance(e, Closed)]
    assert [(u.start_s, len(u.samples)) for u in got] == [(u.start_s, len(u.samples)) for u in want]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"mode": "loud"}, "mode"), ({"onset_probability": 0.2, "offset_probability": 0.3}, "offset"),
     ({"end_silence_ms": 0}, "positive"), ({"trailing_silence_ms": 900}, "trailing"),
     ({"settle_silence_ms": 100}, "settle")],
)  # fmt: skip
def test_config_is_validated(kwargs, match):
    with pytest.raises(ValueError, match=match):
        EndpointerConfig(**kwargs)


def test_the_snr_estimate_follows_the_mixed_in_noise_level(manifest):
    pink = [e for e in manifest["files"] if e.get("split") == "natural"
            and e.get("noise") == "pink" and e["category"] == "command"]  # fmt: skip
    median = {}
    for snr in (5, 20):
        found = [u.snr_db for e in [e for e in pink if e["snr_db"] == snr][:4]
                 for u in file_utterances(FIXTURES_DIR / e["file"])]  # fmt: skip
        median[snr] = float(np.median(found))
    assert median[5] + 6 < median[20]


def test_no_snr_estimate_without_a_background():
    (utt,) = _utts("vad-long-silence")  # digital silence around the command
    assert utt.snr_db is None


def test_end_of_speech_is_when_the_last_speech_was_captured():
    """The latency clock starts at the person's last word, not at the close: the closing
    silence counts."""
    samples = np.concatenate([read_audio(person("yes")), np.zeros(16000, np.int16)])
    ep = Endpointer()
    closed = []
    for b in blocks_of(samples):
        end = 1000.0 + b.t_start_s + b.duration_s  # when the block's last sample was captured
        block = AudioBlock(b.samples, b.sample_rate_hz, b.t_start_s, end)
        closed += [e for e in ep.feed(block) if isinstance(e, Closed)]
    (c,) = closed
    kept = EndpointerConfig().trailing_silence_ms / 1000
    assert c.utterance.end_of_speech_at == pytest.approx(1000.0 + c.utterance.end_s - kept,
                                                         abs=0.04)  # fmt: skip


def test_other_rates_are_refused():
    with pytest.raises(ValueError, match="16000 Hz"):
        Endpointer().feed(AudioBlock(np.zeros(480, np.int16), 8000, 0.0))
