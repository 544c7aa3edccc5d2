"""Every fixture replayed through PocketSphinx: command accuracy per noise level, rejection.

The floors are the rates measured with ``python -m benchmarks speech`` (docs/speech.md) less a
small margin; they guard against regressions, they are not the targets (which this engine does
not reach on synthesized voices).
"""

from __future__ import annotations

import numpy as np
import pytest

from assistant.paths import FIXTURES_DIR
from assistant.speech import pocketsphinx
from assistant.speech.endpoint import EndpointerConfig
from assistant.speech.evaluate import load_manifest, replay_manifest, summarize
from assistant.speech.pocketsphinx import PocketSphinxRecognizer
from assistant.speech.sources import file_utterances
from assistant.speech.types import SAMPLE_RATE_HZ, Utterance

FLOORS = {
    "accuracy_tune_clean": 0.62,
    "accuracy_tune_20db": 0.53,
    "accuracy_tune_10db": 0.49,
    "accuracy_tune_5db": 0.45,
    "accuracy_heldout_clean": 0.49,
    "accuracy_heldout_20db": 0.29,
    "accuracy_heldout_10db": 0.40,
    "accuracy_heldout_5db": 0.20,
    "accuracy_natural_clean": 0.93,
    "accuracy_natural_20db": 0.76,
    "accuracy_natural_10db": 0.57,
    "accuracy_natural_5db": 0.40,
}
"""Measured with the denoiser (55 clips per level for each espeak-ng split, 110 for the natural
voices): tuning 0.709 / 0.582 / 0.527 / 0.491, held-out 0.509 / 0.327 / 0.455 / 0.255, natural
0.973 / 0.836 / 0.645 / 0.482; floors ~5 points under the lower of these and the round before
(0.673 / 0.582 / 0.545 / 0.509, 0.545 / 0.345 / 0.455 / 0.255, 0.973 / 0.818 / 0.627 /
0.455)."""
MAX_FALSE_ACCEPT_RATE = 0.05
"""Measured 3/114 (2.6%) on non-command speech and noise (all three by real people); target 3%."""
MAX_REAL_FALSE_ACCEPTS = 4
"""Measured 3 of the 26 real recordings of people (5 without the background words)."""
MAX_WRONG_COMMAND_RATE = 0.08
"""Measured 4.7% of command clips accepted as a different command (4.1% the round before)."""
DENOISE_GAIN_10DB = 0.08
"""Natural voices at 10 dB: measured 0.482 without the denoiser, 0.645 with it."""


@pytest.fixture(scope="module")
def figures(replayed):
    return summarize(replayed)


@pytest.mark.parametrize("level", sorted(FLOORS))
def test_command_accuracy_per_noise_level(figures, level):
    assert figures[level] >= FLOORS[level], {k: round(v, 3) for k, v in figures.items()}


def test_the_denoiser_wins_in_noise(sphinx, parser, figures):
    noisy = [e for e in load_manifest() if e.get("split") == "natural" and e.get("snr_db") == 10]
    off = EndpointerConfig(denoise=False)
    plain = summarize(replay_manifest(sphinx, parser, noisy, config=off))
    assert figures["accuracy_natural_10db"] >= plain["accuracy_natural_10db"] + DENOISE_GAIN_10DB


def test_a_phrase_that_leaves_speech_unexplained_is_rejected(sphinx, monkeypatch):
    # "please read me a story": the decoder's best phrase is "please <0.85 s of silence> do".
    (utt,) = file_utterances(FIXTURES_DIR / "natnon-015-clean.flac")
    rejected = sphinx.transcribe(utt)
    assert rejected.reason == "out_of_grammar"
    monkeypatch.setattr(pocketsphinx, "MAX_INNER_PAUSE_S", 10.0)
    assert sphinx.transcribe(utt).text == "please do"


def test_accuracy_falls_with_noise(figures):
    assert figures["accuracy_clean"] > figures["accuracy_10db"] > figures["accuracy_5db"]


def test_non_command_audio_is_rejected(figures, replayed):
    assert figures["false_accept_rate"] <= MAX_FALSE_ACCEPT_RATE, [
        (r.entry["file"], [h.transcript.text for h in r.accepted])
        for r in replayed
        if r.false_accept
    ]


def test_real_people_saying_non_commands_are_mostly_rejected(figures, replayed):
    """PocketSphinx's own recordings of people (card names, digits, a novel read aloud): the
    phone loop alone let 5 of 26 through; the background words leave the measured 3."""
    assert figures["n_reject_clips_real"] == 26
    assert figures["false_accepts_real"] <= MAX_REAL_FALSE_ACCEPTS, [
        (r.entry["file"], [h.transcript.text for h in r.accepted])
        for r in replayed
        if r.false_accept and r.entry["split"] == "real"
    ]


def test_misrecognized_commands_are_mostly_rejected_not_executed(figures):
    assert figures["wrong_command_executed_rate"] <= MAX_WRONG_COMMAND_RATE


def test_a_person_asking_for_too_far_is_refused_with_the_reason(replayed):
    """A real recording of "go forward ten meters": beyond the arm's reach, so refused with the
    reason; before the recognizer listened for such amounts it heard "ten millimetres"."""
    asked = [r for r in replayed if r.entry.get("reason") == "out_of_range"]
    assert len(asked) == 2  # clean and in noise
    clean = next(r for r in asked if r.entry["snr_db"] is None)
    assert [h.parse.reason for h in clean.heard] == ["out_of_range"]
    assert not any(r.accepted for r in asked)


def test_no_pure_noise_clip_is_ever_executed(replayed):
    """Coughs, claps, music, silence and noise alone: never a command."""
    noise = [r for r in replayed if r.entry["category"] == "noise"]
    assert len(noise) >= 15
    assert [r.entry["file"] for r in noise if r.accepted] == []


def test_rejected_utterances_carry_a_reason_and_no_commands(replayed):
    for r in replayed:
        for h in r.heard:
            if h.parse.kind == "rejected":
                assert h.parse.reason in {
                    "out_of_grammar",
                    "low_confidence",
                    "no_speech",
                    "out_of_range",
                }
                assert h.parse.commands == () and h.chosen_index is None


def test_nbest_is_ordered_confidences_in_range(replayed):
    for r in replayed:
        for h in r.heard:
            t = h.transcript
            assert 0.0 <= t.confidence <= 1.0
            if t.nbest:
                assert t.nbest[0].text == t.text
                assert len({x.text for x in t.nbest}) == len(t.nbest)
                assert abs(sum(x.confidence for x in t.nbest) - 1.0) < 1e-6 or t.reason


def test_same_audio_same_result(sphinx, replayed):
    """Replay is deterministic and order-free: the noise floor is seeded per utterance and the
    decoder has no dither of its own, so a clip decoded again, after others, gives the same."""
    clips = [x for x in replayed if x.heard and x.entry["category"] == "command"]
    r = clips[len(clips) // 2]
    sphinx.transcribe(clips[-1].heard[0].utterance)
    again = sphinx.transcribe(r.heard[0].utterance)
    assert again.text == r.heard[0].transcript.text
    assert again.nbest == r.heard[0].transcript.nbest


def test_silence_gives_no_speech(sphinx):
    silent = Utterance(np.zeros(SAMPLE_RATE_HZ, np.int16), 0.0, 1.0, "file")
    t = sphinx.transcribe(silent)
    assert t.reason in {"no_speech", "out_of_grammar"} and t.text == ""


def test_taught_phrases_join_the_grammar_and_unknown_words_are_dropped(phrases):
    rec = PocketSphinxRecognizer([*phrases[:50], "scoot over", "zorbleflax left"])
    assert "scoot over" in rec.phrases
    assert "zorbleflax left" not in rec.phrases
    assert rec.missing_words == {"zorbleflax"}


def test_keyphrase_mode_decodes(phrases, replayed):
    rec = PocketSphinxRecognizer(phrases, mode="kws")
    clip = next(r for r in replayed if r.entry["file"].endswith("-tune-clean.flac"))
    t = rec.transcribe(clip.heard[0].utterance)
    assert t.engine == "pocketsphinx-kws"
    assert t.text == "" or t.text in rec.phrases


def test_a_clip_decodes_the_same_whatever_was_decoded_before_it(phrases):
    """The front end starts fresh at each utterance (``reset``): before, PocketSphinx's noise
    removal carried its estimate over, and this pink-noise clip was heard as "bring it left"
    after the white-noise clip and rejected on its own."""
    target = list(file_utterances(FIXTURES_DIR / "nat-017-1-pink-10db.flac"))
    before = list(file_utterances(FIXTURES_DIR / "nat-016-1-white-10db.flac"))
    alone = PocketSphinxRecognizer(phrases)
    after = PocketSphinxRecognizer(phrases)
    for u in before:
        after.transcribe(u)
    for u in target:
        a, b = alone.transcribe(u), after.transcribe(u)
        assert (a.text, a.reason) == (b.text, b.reason)


def test_the_forced_phrase_is_a_phrase_and_leaves_the_decoder_as_it_was(sphinx):
    """Without its garbage loop the grammar gives even a cough a phrase (a second opinion for
    ``pocketsphinx+whisper``, never executed alone); decoding after it is unchanged."""
    unchecked = EndpointerConfig(min_speech_ms=0)  # (Silero's check drops the cough itself)
    (cough,) = file_utterances(FIXTURES_DIR / "noise-cough-1.flac", config=unchecked)
    (command,) = file_utterances(FIXTURES_DIR / "nat-011-0-clean.flac")
    before = sphinx.transcribe(cough)
    assert before.reason == "out_of_grammar"
    assert sphinx.forced_phrase(cough.samples) in sphinx.phrases
    assert sphinx.forced_phrase(command.samples) == "move down a little"
    after = sphinx.transcribe(cough)
    assert (after.text, after.reason) == (before.text, before.reason)
    assert sphinx.transcribe(command).text == "move down a little"
    assert PocketSphinxRecognizer(["stop", "go"], reject=False).forced_phrase(cough.samples) is None
    assert sphinx.forced_phrase(np.zeros(0, np.int16)) is None
