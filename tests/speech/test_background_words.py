"""The garbage loop's background words: everyday English that no phrase uses."""

from __future__ import annotations

from assistant.speech import pocketsphinx
from assistant.speech.pocketsphinx import (
    BACKGROUND_WORD_WEIGHT,
    GARBAGE_PHONE_PROB,
    background_words,
    garbage_fsg,
    weighted_fsg,
)

_PHONES = {"the": "DH AH", "of": "AH V", "you": "Y UW", "move": "M UW V", "a": "AH"}


def test_the_most_frequent_words_come_first_and_the_phrases_words_never():
    words = background_words({"a", "move"}, _PHONES.get, count=3)
    assert list(words) == ["the", "of", "you"]  # the list's order, "a" and "move" left out
    assert words == {"the": 2, "of": 2, "you": 2}


def test_the_shipped_list_is_frequent_english_in_the_dictionary(sphinx):
    words = background_words(set(), sphinx._decoder.lookup_word, count=300)
    assert len(words) == 300
    assert {"the", "of", "you", "what", "day"} <= set(words)


def test_each_word_weighs_a_fixed_share_of_its_phones():
    fsg = garbage_fsg(weighted_fsg({"move down": 1.0}), words={"clubs": 5})
    loop_arcs = [line.split() for line in fsg.splitlines() if line.endswith(" clubs")]
    weights = sorted(float(t[3]) for t in loop_arcs)
    assert len(weights) == 2  # entering the loop, and within it
    assert abs(weights[1] - BACKGROUND_WORD_WEIGHT * GARBAGE_PHONE_PROB**5) < 1e-12


def test_a_missing_list_leaves_the_phone_loop_alone(tmp_path, monkeypatch, caplog):
    monkeypatch.setattr(pocketsphinx, "BACKGROUND_WORDS_FILE", tmp_path / "absent.txt")
    assert background_words(set(), _PHONES.get) == {}
    assert "no background words" in caplog.text


def test_a_taught_phrase_is_never_background(phrases, monkeypatch):
    """A user's taught words are phrase words, so the recognizer leaves them out of the loop."""
    from assistant.speech.pocketsphinx import PocketSphinxRecognizer

    excluded: list[set[str]] = []

    def spy(exclude, pronounce, count=pocketsphinx.BACKGROUND_WORD_COUNT):
        excluded.append(set(exclude))
        return background_words(exclude, pronounce, count)

    monkeypatch.setattr(pocketsphinx, "background_words", spy)
    rec = PocketSphinxRecognizer([*phrases, "what a day"])
    assert "what a day" in rec.phrases
    assert {"what", "day", "move", "down"} <= excluded[0]
