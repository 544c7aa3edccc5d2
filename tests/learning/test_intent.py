"""The intent engine as the dialogue drives it: observe, reset, learn, load."""

from __future__ import annotations

import pytest

from assistant.errors import ModelMissing
from assistant.learning.intent import SETTINGS, IntentEngine
from assistant.learning.patterns import PatternTable
from assistant.learning.stages import StageClassifier

HABIT = ["TD", "RL", "F", "F", "F", "D", "D", "O", "C"]
STAGES = ["R", "R", "T", "T", "T", "T", "T", "G", "G"]


def _engine(**options) -> IntentEngine:
    table = PatternTable().fit([HABIT, HABIT])
    stages = StageClassifier(train_window=3).fit([(HABIT, STAGES)] * 2)
    return IntentEngine(table, stages, **options)


def test_predicts_next_and_detects_the_approach():
    engine = _engine(**SETTINGS["unfiltered"])
    intents = [engine.observe(p) for p in HABIT[:5]]
    assert intents[0].next_command is None and intents[0].stage is None  # one command only
    assert intents[1].next_command == "F" and intents[1].next_probability == 1.0
    assert intents[2].stage is not None  # three commands: a window to classify
    assert intents[4].stage == "T" and intents[4].approach
    assert 0.0 < intents[4].stage_probability <= 1.0
    assert intents[4].next_command == "D"


def test_offline_keeps_and_online_clears_between_sessions():
    offline = _engine(mode="offline")
    online = _engine(mode="online")
    for engine in (offline, online):
        engine.reset()
        engine.observe("TD")
        first = engine.observe("RL")
        engine.reset()
        engine.observe("TD")
        again = engine.observe("RL")
        if engine.mode == "offline":
            assert first.next_command == "F" and again.next_command == "F"
        else:  # the online table knows only the current session
            assert first.next_command is None and again.next_command is None


def test_learn_extends_the_table_but_not_twice():
    engine = _engine()
    before = engine.table.n_commands_
    for p in HABIT:
        engine.observe(p)
    assert engine.table.n_commands_ == before + len(HABIT)  # observe learns as it goes
    assert engine.learn(list(HABIT)) is False  # the observed session is already in
    assert engine.learn([*HABIT, "U"]) is False  # nor with a command it was not shown
    assert engine.table.n_commands_ == before + len(HABIT)
    engine.reset()
    assert engine.learn(["U", "U", "U"]) is True  # a recorded session it did not observe
    assert engine.table.n_commands_ == before + len(HABIT) + 3


def test_filtered_reports_stage_only_after_a_predicted_command():
    engine = _engine(filtered=True, test_window=2)
    engine.observe("TD")
    assert engine.observe("RL").stage is None  # RL was not predicted
    assert engine.observe("F").stage is not None  # F was predicted after TD RL


def test_the_confident_reading_passes_a_predicted_command_even_when_it_came_out_wrong():
    """Issue 18: the paper's filter passes commands "predicted with greater than 70% certainty";
    ``confident`` does not also ask that the prediction came true (``right``, the default)."""
    for filter_on, passed in (("right", False), ("confident", True)):
        engine = _engine(filtered=True, test_window=2, filter_on=filter_on)
        engine.observe("TD")
        assert engine.observe("RL").next_command == "F"  # F predicted ...
        assert (engine.observe("B").stage is not None) is passed  # ... and B came
    assert SETTINGS["confident"] == {**SETTINGS["paper"], "filter_on": "confident"}
    with pytest.raises(ValueError, match="filter_on"):
        _engine(filter_on="sometimes")


def test_save_load_and_missing_models(tmp_path):
    engine = _engine()
    engine.save(tmp_path)
    loaded = IntentEngine.load(tmp_path, threshold=0.7)
    loaded.observe("TD")
    assert loaded.observe("RL").next_command == "F"
    with pytest.raises(ModelMissing, match="learn fit"):
        IntentEngine.load(tmp_path / "nothing")
    with pytest.raises(ValueError, match="mode"):
        _engine(mode="sometimes")


def test_the_default_is_the_papers_configuration():
    """Issue 19: filtered, test window 2, predictions with p strictly greater than 0.7."""
    engine = _engine()
    assert (engine.filtered, engine.test_window, engine.threshold, engine.strict) == (
        True,
        2,
        0.7,
        True,
    )
    assert SETTINGS["paper"] == {
        "threshold": 0.7,
        "strict": True,
        "test_window": 2,
        "filtered": True,
    }
    # P(C | A B) = 7/10 exactly: "greater than 70 %" does not predict it, p >= 0.7 does
    table = PatternTable().fit([["A", "B", "C"]] * 7 + [["A", "B", "D"]] * 3)
    stages = StageClassifier(train_window=2).fit([(["A", "B", "C"], ["T", "T", "T"])] * 2)
    for name, predicted in (("paper", None), ("unfiltered", "C")):
        engine = IntentEngine(table.copy(), stages, **SETTINGS[name])
        engine.observe("A")
        assert engine.observe("B").next_command == predicted


def test_a_habit_the_person_showed_twice_wins_over_the_corpus():
    """Issue 30: two identical sessions barely moved a table of 1,119 corpus commands. With the
    person's own table first, their twice-repeated habit is predicted where the seed corpus
    predicts something else (or nothing)."""
    from assistant import paths

    shared = PatternTable.load(paths.MODELS_DIR / "patterns.json")
    stages = StageClassifier.load(paths.MODELS_DIR / "stages.json")
    habit = ["TD", "TD", "RL", "L", "B", "D", "D", "C", "U"]
    corpus_guess = IntentEngine(shared.copy(), stages, **SETTINGS["paper"])
    guesses = [corpus_guess.observe(p).next_command for p in habit[:-1]]
    assert guesses != habit[1:]  # the corpus does not know this person
    engine = IntentEngine(shared.copy(), stages, **SETTINGS["personal"])
    for _ in range(2):
        engine.reset()
        for p in habit:
            engine.observe(p)
    engine.reset()
    intents = [engine.observe(p) for p in habit[:-1]]
    predicted = [i.next_command for i in intents]
    # From the second command on (the paper's pattern starts with two) every next one is theirs.
    assert predicted[1:] == habit[2:]
    assert all(i.next_seen == i.next_total == 2 for i in intents[1:])
    assert engine.own is not None and engine.own.n_commands_ == 3 * len(habit) - 1


def test_the_early_move_is_offered_only_for_an_object_grasped_before():
    from assistant.learning.orientation import OrientationPrediction

    def early(source: str, settings: str) -> list[bool]:
        hint = OrientationPrediction(-90.0, 30.0, source, grasps=2)
        engine = _engine(**SETTINGS[settings], orientation=hint)
        return [engine.observe(p).habit_grasps == 2 for p in HABIT[:4]]

    assert early("own", "personal") == [True, False, False, False]  # after the first command
    assert early("everyone", "personal") == [False] * 4  # nobody's but theirs
    assert early("own", "paper") == [False] * 4  # the paper's trigger only
