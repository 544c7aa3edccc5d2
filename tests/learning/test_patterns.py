"""The pattern table: what recurs, the next-command distributions, incremental = batch, JSON."""

from __future__ import annotations

import json

import pytest

from assistant.errors import ModelMissing, NotFittedError
from assistant.learning.patterns import PatternTable

CORPUS = [list("ABCAB"), list("ABD"), list("CAB")]


def test_recurring_patterns_and_counts_by_hand():
    table = PatternTable().fit(CORPUS)
    # "AB" occurs 4 times (twice in ABCAB, once in ABD, once in CAB); "CA" twice; "CAB" twice.
    assert table.occurrences(list("AB")) == 4
    assert table.occurrences(list("CA")) == 2
    assert table.occurrences(list("CAB")) == 2
    assert table.occurrences(list("BC")) == 1
    assert list("AB") in table and list("CAB") in table
    assert list("BC") not in table and list("ABC") not in table
    assert sorted("".join(p) for p, _ in table.patterns()) == ["AB", "CA", "CAB"]
    assert table.n_patterns_ == 3
    # "AB" was followed by C (in ABCAB) and D (in ABD); the two other occurrences end a sequence.
    assert table.next_counts(list("AB")) == {"C": 1, "D": 1}
    assert table.distribution(list("AB")) == {"C": 0.5, "D": 0.5}
    assert table.distribution(list("BC")) == {}  # not in the table
    assert table.n_commands_ == 11
    assert table.n_sequences_ == 3


def test_patterns_never_cross_sequences():
    table = PatternTable().fit([list("AB"), list("BA"), list("AB")])
    assert table.occurrences(list("BB")) == 0
    assert table.next_counts(list("AB")) == {}


def test_length_limits():
    table = PatternTable(min_length=2, max_length=3).fit([list("AAAAA"), list("AAAAA")])
    assert table.length_histogram() == {2: 1, 3: 1}
    assert table.occurrences(list("AA")) == 8
    assert table.occurrences(list("AAA")) == 6
    assert list("AAAA") not in table
    assert "AB" not in table  # a string is one token, not a pattern


def test_incremental_equals_batch_and_partial_fit_extends():
    whole = PatternTable().fit(CORPUS)
    parts = PatternTable().fit(CORPUS[:1])
    for sequence in CORPUS[1:]:
        parts.partial_fit(sequence)
    assert whole.to_dict() == parts.to_dict()


def test_json_round_trip(tmp_path):
    table = PatternTable().fit(CORPUS)
    path = table.save(tmp_path / "patterns.json")
    again = PatternTable.load(path)
    assert again.to_dict() == table.to_dict()
    data = json.loads(path.read_text())
    assert data["n_patterns"] == 3
    # learning continues exactly after a reload
    table.partial_fit(list("ABC"))
    again.partial_fit(list("ABC"))
    assert again.to_dict() == table.to_dict()


def test_not_fitted_and_bad_files(tmp_path):
    with pytest.raises(NotFittedError, match="not fitted"):
        PatternTable().occurrences(list("AB"))
    with pytest.raises(ModelMissing, match="learn fit"):
        PatternTable.load(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "something else"}')
    with pytest.raises(ModelMissing, match="not a readable pattern table"):
        PatternTable.load(bad)
    with pytest.raises(ValueError, match="min_length"):
        PatternTable(min_length=3, max_length=2).fit([list("AB")])


def test_any_tokens_not_only_primitives():
    table = PatternTable().fit([["the", "cat", "sat"], ["the", "cat", "ran"]])
    assert table.distribution(["the", "cat"]) == {"sat": 0.5, "ran": 0.5}


def test_batch_fit_equals_command_by_command_learning():
    from assistant.learning.synthetic import synthetic_stream

    sequences = synthetic_stream(3000, seed=3)
    batch = PatternTable().fit(sequences)
    incremental = PatternTable().fit([])
    for sequence in sequences:
        incremental.partial_fit(sequence)
    assert batch.to_dict() == incremental.to_dict()
    assert batch.n_patterns_ > 100


def test_vocabulary_growth_recodes_keys():
    words = [f"w{i}" for i in range(40)]  # more than 4 bits of symbols: the keys are re-coded
    sequences = [words[:20], words[:20], words[20:], [*words[20:], "w0", "w1"]]
    table = PatternTable().fit(sequences)
    assert table.bits_ >= 6
    streamed = PatternTable().fit([])
    for s in sequences:
        streamed.partial_fit(s)
    assert streamed.to_dict() == table.to_dict()
    assert table.distribution(["w0", "w1"]) == {"w2": 1.0}


def test_patterns_seen_once_are_held_back_but_every_recurring_one_is_exact():
    """Issue 19: a large vocabulary's many once-seen long patterns are written only if needed."""
    from assistant.learning.synthetic import shell_like_stream

    trace = shell_like_stream(3_000, vocabulary=300, users=3, seed=2)
    streamed = PatternTable()
    for line in trace:
        streamed.partial_fit(line)
    batch = PatternTable().fit(trace).copy()  # a copy writes everything held back
    assert streamed._pending and not batch._pending
    assert len(streamed._occ) < len(batch._occ) / 2
    assert streamed.n_patterns_ == batch.n_patterns_  # without completing
    for pattern, _ in batch.patterns():
        assert streamed.next_counts(pattern) == batch.next_counts(pattern)
    assert streamed.to_dict() == batch.to_dict()  # saving writes everything held back
    assert not streamed._pending
