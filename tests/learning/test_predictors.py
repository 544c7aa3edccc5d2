"""The paper's algorithm step by step on hand-made sequences, beside back-off and frequency."""

from __future__ import annotations

import pytest

from assistant.learning.evaluate import Tally, evaluate, run_sequence
from assistant.learning.patterns import PatternTable
from assistant.learning.predictors import (
    BackoffPredictor,
    FrequencyPredictor,
    PaperPredictor,
    Predictor,
    make_predictor,
)


def _walk(predictor, sequence):
    """(prediction before each command, len(C) after it)."""
    predictor.reset()
    out = []
    for command in sequence:
        guess = predictor.predict()
        predictor.observe(command)
        out.append((None if guess is None else guess.command, predictor.pattern_length))
    return out


def test_pattern_starts_with_two_commands_and_clears_when_missing():
    table = PatternTable().fit([list("ABC"), list("ABC")])  # AB -> C (2), BC, ABC recur
    paper = PaperPredictor(table, threshold=0.5, learn=False)
    steps = _walk(paper, list("ABCDABX"))
    assert steps == [
        (None, 1),  # A: C = [A], too short to look up
        (None, 2),  # B: C = AB, in the table
        ("C", 3),  # predicted C from AB (p = 1): +1; C = ABC, in the table
        (None, 0),  # ABC has no next command: no guess; ABCD is missing -> cleared
        (None, 1),  # A starts a new C
        (None, 2),  # AB again
        ("C", 0),  # predicted C, actual X: -1; ABX missing -> cleared
    ]
    tally = run_sequence(PaperPredictor(table, threshold=0.5, learn=False), list("ABCDABX"))
    assert (tally.predictions, tally.correct, tally.net) == (2, 1, 0)


def test_pattern_clears_past_twelve_and_the_next_command_starts_anew():
    table = PatternTable().fit([list("A" * 14), list("A" * 14)])
    paper = PaperPredictor(table, threshold=0.5, learn=False)
    steps = _walk(paper, list("A" * 15))
    lengths = [c for _, c in steps]
    assert lengths == [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 0, 1, 2]
    guesses = [g for g, _ in steps]
    # predictions before commands 3..13 (C of length 2..12); none before 14 and 15
    assert guesses == [None, None] + ["A"] * 11 + [None, None]
    tally = run_sequence(PaperPredictor(table, threshold=0.5, learn=False), list("A" * 15))
    assert (tally.predictions, tally.net) == (11, 11)
    # back-off never clears: it predicts before every command from the third on
    tally = run_sequence(BackoffPredictor(table, threshold=0.5, learn=False), list("A" * 15))
    assert (tally.predictions, tally.net) == (13, 13)


@pytest.mark.parametrize(("threshold", "predicts"), [(0.74, True), (0.75, True), (0.76, False)])
def test_threshold_on_both_sides(threshold, predicts):
    table = PatternTable().fit([list("ABC"), list("ABC"), list("ABC"), list("ABD")])  # P(C|AB)=.75
    paper = PaperPredictor(table, threshold=threshold, learn=False)
    paper.reset()
    paper.observe("A")
    paper.observe("B")
    guess = paper.predict()
    assert (guess is not None) == predicts
    if predicts:
        assert guess.command == "C" and guess.probability == pytest.approx(0.75)
    assert paper.ranked(3) == [("C", 0.75), ("D", 0.25)]  # candidates ignore the threshold


def test_online_learning_within_a_sequence_scores_by_hand():
    # Learning as it goes from an empty table: ABAB AB...
    # after A B A B: "AB" occurred twice (recurs), its one successor so far is A.
    paper = PaperPredictor(threshold=0.5)
    tally = run_sequence(paper, list("ABABAB"))
    # A: C=[A]; B: C=AB (once so far, missing) -> clear; A: C=[A]; B: C=AB (twice: in);
    # before the 5th: AB -> A (p=1), right (+1); C=ABA, which occurred at 1-3 and 3-5: in;
    # before the 6th: ABA -> B (from 1-3, p=1), right (+1).
    assert (tally.predictions, tally.correct) == (2, 2)
    # the same stream without learning (an empty, frozen table) never predicts
    frozen = PaperPredictor(PatternTable().fit([]), threshold=0.5, learn=False)
    assert run_sequence(frozen, list("ABABAB")).predictions == 0


def test_offline_keeps_online_forgets():
    sessions = [list("DDDFFD"), list("DDDFFD")]
    offline, online = PaperPredictor(threshold=0.5), PaperPredictor(threshold=0.5)
    scores = {"offline": [], "online": []}
    for sequence in sessions:
        online.forget()
        scores["offline"].append(run_sequence(offline, sequence).net)
        scores["online"].append(run_sequence(online, sequence).net)
    assert scores["offline"][0] == scores["online"][0]  # same start: an empty table
    assert scores["offline"][1] > scores["online"][1]  # the repeat is known offline only
    assert scores["online"][1] == scores["online"][0]


def test_frequency_baseline():
    freq = FrequencyPredictor(threshold=0.5)
    assert freq.predict() is None
    for command in "DDF":
        freq.observe(command)
    guess = freq.predict()
    assert guess.command == "D" and guess.probability == pytest.approx(2 / 3)
    freq.forget()
    assert freq.ranked() == []


def test_protocol_and_factory():
    for name in ("paper", "backoff", "frequency", "ipam"):
        predictor = make_predictor(name, threshold=0.7)
        assert isinstance(predictor, Predictor)
        assert predictor.name == name
    with pytest.raises(ValueError, match="expected one of"):
        make_predictor("oracle")


def test_evaluate_counts_and_top_k():
    score = evaluate(PaperPredictor(threshold=0.5), [list("ABC"), list("ABC"), list("ABD")])
    # seq 1: nothing recurs yet; seq 2: AB recurs after its B, predicts C (+1), ABC recurs;
    # seq 3: AB -> C predicted, D given (-1).
    assert (score.tokens, score.predictions, score.correct, score.net) == (9, 2, 1, 0)
    # D never followed AB before, so it is in no candidate list: top-1 = top-3 = 1/9
    assert score.top1 == pytest.approx(1 / 9) and score.top3 == pytest.approx(1 / 9)
    assert score.us_per_token > 0
    assert Tally(tokens=3, predictions=2, correct=1).net == 0


def test_frequency_ties_go_to_the_first_seen_and_ranked_keeps_up():
    freq = FrequencyPredictor()
    for command in "BAAB":
        freq.observe(command)
    assert freq.predict().command == "B"  # 2 each: B was seen first
    freq.observe("C")
    freq.observe("C")
    freq.observe("C")
    assert [c for c, _ in freq.ranked(3)] == ["C", "B", "A"]
    assert freq.ranked(5)[:3] == freq.ranked(3)
    assert freq.ranked(1) == [("C", 3 / 7)]


def test_ipam_update_on_a_hand_worked_sequence():
    """Issue 19: Davison & Hirsh's rule, alpha 0.8, on A B A, worked by hand.

    A: default {A: .2}; row A made from it, {A: .2}.
    B after A: row A {A: .16, B: .2}; default {A: .16, B: .2}; row B made, {A: .16, B: .2}.
    A after B: row B {A: .128 + .2, B: .16}; default the same.
    """
    from assistant.learning.ipam import IpamPredictor

    ipam = IpamPredictor(alpha=0.8)
    assert ipam.predict() is None
    ipam.observe("A")
    assert ipam.probability("A") == pytest.approx(0.2)  # row A, a copy of the default
    ipam.observe("B")
    assert ipam.probability("A") == pytest.approx(0.16)  # row B
    assert ipam.probability("B") == pytest.approx(0.2)
    ipam.observe("A")
    assert ipam.rows_["B"].p("A") == pytest.approx(0.328)
    assert ipam.rows_["B"].p("B") == pytest.approx(0.16)
    assert ipam.default_.p("A") == pytest.approx(0.328)
    guess = ipam.predict()  # after A: row A {A: .16, B: .2}
    assert (guess.command, guess.probability) == ("B", pytest.approx(0.2))
    assert ipam.ranked(3) == [("B", pytest.approx(0.2)), ("A", pytest.approx(0.16))]
    ipam.reset()  # a new sequence: the default row predicts
    assert ipam.predict().command == "A"
    frozen = IpamPredictor(learn=False)
    frozen.observe("A")
    assert frozen.predict() is None


def test_ipam_rows_stay_exact_over_long_runs():
    """The scaled rows fold their scale back in before it underflows; P stays a probability."""
    from assistant.learning.ipam import IpamPredictor

    ipam = IpamPredictor(alpha=0.5)
    for _ in range(2000):
        ipam.observe("A")
    assert ipam.probability("A") == pytest.approx(1.0)
    ipam.observe("B")
    ipam.observe("A")
    assert ipam.probability("B") == pytest.approx(0.5)  # row A: B once, just now
    with pytest.raises(ValueError, match="0 < alpha < 1"):
        IpamPredictor(alpha=1.0)


def test_backoff_beats_ipam_top1_on_a_shell_like_trace():
    """Issue 19: on a long trace with hundreds of distinct commands and drift."""
    from assistant.learning.synthetic import shell_like_stream

    trace = shell_like_stream(12_000, vocabulary=1000, users=6, seed=3)
    assert len({t for line in trace for t in line}) > 150
    backoff = evaluate(make_predictor("backoff"), trace)
    ipam = evaluate(make_predictor("ipam"), trace)
    assert backoff.top1 > ipam.top1


def test_backoff_falls_back_to_shorter_contexts_and_frequency():
    backoff = BackoffPredictor(threshold=None)
    backoff.reset()
    assert backoff.predict() is None
    for command in "ABAB":
        backoff.observe(command)
    assert backoff.predict().command == "A"  # after ...B: A followed B before
    backoff.observe("Z")  # never seen: no context recurs, the most frequent command
    guess = backoff.predict()
    assert guess.command == "A" and guess.pattern_length == 0


def test_one_walk_scored_at_every_threshold_equals_one_run_per_threshold():
    from assistant.learning.evaluate import evaluate_thresholds
    from assistant.learning.synthetic import synthetic_stream

    stream = synthetic_stream(2_000, seed=4)
    thresholds = [0.3, 0.5, 0.7, 0.8]
    walked = evaluate_thresholds(PaperPredictor(threshold=None), stream, thresholds)
    for score, t in zip(walked, thresholds, strict=True):
        alone = evaluate(PaperPredictor(threshold=t), stream)
        assert (score.threshold, score.predictions, score.correct, score.top1) == (
            t,
            alone.predictions,
            alone.correct,
            alone.top1,
        )
    with pytest.raises(ValueError, match="without a threshold"):
        evaluate_thresholds(PaperPredictor(threshold=0.7), stream, thresholds)
