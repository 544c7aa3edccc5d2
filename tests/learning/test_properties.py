"""Properties over random streams: batch = incremental, C is a suffix, seeds reproduce."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from assistant.learning import BackoffPredictor, PaperPredictor, PatternTable
from assistant.learning.synthetic import synthetic_sessions

streams = st.lists(st.lists(st.sampled_from(["D", "F", "L", "O", "C"]), max_size=30), max_size=6)


@settings(max_examples=40, deadline=None)
@given(streams)
def test_batch_fit_equals_incremental(sequences):
    batch = PatternTable().fit(sequences)
    incremental = PatternTable().fit([])
    for s in sequences:
        incremental.partial_fit(s)
    assert batch.to_dict() == incremental.to_dict()


@settings(max_examples=40, deadline=None)
@given(streams, st.integers(min_value=2, max_value=5))
def test_the_prediction_pattern_is_a_recurring_suffix_never_longer_than_max(sequences, max_len):
    paper = PaperPredictor(PatternTable(max_length=max_len).fit([]), threshold=0.5)
    for sequence in sequences:
        paper.reset()
        for i, command in enumerate(sequence):
            guess = paper.predict()
            if guess is not None:
                assert paper.pattern_length >= 2 and guess.probability >= 0.5
            paper.observe(command)
            c = paper.pattern_length
            assert 0 <= c <= max_len
            if c:
                assert list(paper.pattern) == sequence[i + 1 - c : i + 1]
                if c >= 2:
                    assert paper.pattern in paper.table


@settings(max_examples=25, deadline=None)
@given(streams)
def test_backoff_predicts_whenever_the_paper_does(sequences):
    table = PatternTable().fit(sequences)
    paper = PaperPredictor(table, threshold=None, learn=False)
    backoff = BackoffPredictor(table, threshold=None, learn=False)
    for sequence in sequences:
        paper.reset()
        backoff.reset()
        for command in sequence:
            if paper.predict() is not None:
                assert backoff.predict() is not None
            paper.observe(command)
            backoff.observe(command)


def test_synthetic_sessions_are_seeded():
    assert synthetic_sessions(3, seed=4) == synthetic_sessions(3, seed=4)
    assert synthetic_sessions(3, seed=4) != synthetic_sessions(3, seed=5)
