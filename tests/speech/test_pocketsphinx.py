"""PocketSphinx, still selectable: the grammar with its garbage loop, on a few real clips each.

Its accuracy rates, per voice and noise level, are measured by ``python -m benchmarks speech``;
these tests check behaviours.
"""

from __future__ import annotations

import numpy as np
import pytest
from people import person

from assistant.paths import FIXTURES_DIR
from assistant.speech import pocketsphinx
from assistant.speech.hear import heard_from
from assistant.speech.pocketsphinx import PocketSphinxRecognizer
from assistant.speech.sources import file_utterances
from assistant.speech.types import SAMPLE_RATE_HZ, Utterance

REAL = FIXTURES_DIR / "real" / "pocketsphinx-testdata"


def _heard(rec, parser, path):
    return [heard_from(u, rec.transcribe(u), parser) for u in file_utterances(path)]


def test_a_clean_command_is_heard(sphinx, parser):
    (h,) = _heard(sphinx, parser, FIXTURES_DIR / "nat-011-0-clean.flac")
    assert h.parse.kind == "command" and h.parse.commands[0].primitive == "D"


def test_a_real_person_saying_a_command_word_is_heard(sphinx, parser):
    (h,) = _heard(sphinx, parser, person("down"))
    assert h.parse.kind == "command" and h.parse.commands[0].primitive == "D"


def test_a_person_asking_for_too_far_is_refused_with_the_reason(sphinx, parser):
    """ "go forward ten meters" is beyond the arm's reach: refused with that reason."""
    heard = _heard(sphinx, parser, REAL / "real-000-clean.flac")
    assert [h.parse.reason for h in heard] == ["out_of_range"]


@pytest.mark.parametrize("name", ["real-009-clean", "real-012-clean"])
def test_people_reading_sentences_are_rejected(sphinx, parser, name):
    assert all(h.parse.kind == "rejected" for h in _heard(sphinx, parser, REAL / f"{name}.flac"))


def test_a_phrase_that_leaves_speech_unexplained_is_rejected(sphinx, monkeypatch):
    # "please read me a story": the decoder's best phrase is "please <0.85 s of silence> do".
    (utt,) = file_utterances(FIXTURES_DIR / "natnon-015-clean.flac")
    rejected = sphinx.transcribe(utt)
    assert rejected.reason == "out_of_grammar"
    monkeypatch.setattr(pocketsphinx, "MAX_INNER_PAUSE_S", 10.0)
    assert sphinx.transcribe(utt).text == "please do"


def test_silence_gives_no_speech(sphinx):
    silent = Utterance(np.zeros(SAMPLE_RATE_HZ, np.int16), 0.0, 1.0, "file")
    t = sphinx.transcribe(silent)
    assert t.reason in {"no_speech", "out_of_grammar"} and t.text == ""


def test_taught_phrases_join_the_grammar_and_unknown_words_are_dropped(phrases):
    rec = PocketSphinxRecognizer([*phrases[:50], "scoot over", "zorbleflax left"])
    assert "scoot over" in rec.phrases
    assert "zorbleflax left" not in rec.phrases
    assert rec.missing_words == {"zorbleflax"}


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
        assert (a.text, a.reason, a.nbest) == (b.text, b.reason, b.nbest)
