"""Phase II with what the arm knows: the contract, no oracle, determinism, accuracy, live use."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from assistant.errors import ModelMissing, NotFittedError
from assistant.learning.data import session_labelled
from assistant.learning.pose_stages import (
    CommandStep,
    PoseStageClassifier,
    arm_state,
    steps_of,
)
from assistant.learning.stages import StageClassifier
from assistant.paths import CORPUS_DIR
from assistant.robot.types import ActionResult, RobotState
from assistant.sessions.store import load_session, load_session_folder

HOME = RobotState((0.0, 68.4, -65.1, -45.0, 0.0), (0.3, 0.0, 0.16), -45.0, 0.0, 0.06)


def _at(z: float, *, pitch: float = -90.0, opening: float = 0.06, **kw) -> RobotState:
    return replace(HOME, tool_xyz=(0.3, 0.1, z), pitch_deg=pitch, opening_m=opening, **kw)


# A tiny hand-made set: tilt down from home (R), approach high (T), descend and close low (G).
TINY = [
    (
        [
            CommandStep("TD", "default", HOME, _at(0.14, pitch=-72.0)),
            CommandStep("TD", "default", None, _at(0.13)),
            CommandStep("F", "a_lot", None, _at(0.13)),
            CommandStep("L", "more", None, _at(0.13)),
            CommandStep("D", "more", None, _at(0.03)),
            CommandStep("D", "very_small", None, _at(0.005)),
            CommandStep("C", "default", None, _at(0.005, opening=0.02, gripping="key")),
            CommandStep(
                "U", "default", None, _at(0.04, opening=0.02, gripping="key", holding="key")
            ),
        ],
        ["R", "R", "T", "T", "G", "G", "G", "G"],
    )
] * 3


@pytest.fixture(scope="module")
def corpus():
    """The committed seed corpus: each session's steps and stage labels."""
    sessions = load_session_folder(CORPUS_DIR)
    return [(steps_of(s), session_labelled(s)[1]) for s in sessions]


@pytest.fixture(scope="module")
def split(corpus):
    order = np.random.default_rng(7).permutation(len(corpus))
    return [corpus[i] for i in order[:40]], [corpus[i] for i in order[40:]]


@pytest.fixture(scope="module")
def fitted(split):
    return PoseStageClassifier(train_window=3).fit(split[0])


def test_sklearn_contract():
    clf = PoseStageClassifier(train_window=2, alpha=0.5, label="last")
    assert (clf.train_window, clf.alpha, clf.label) == (2, 0.5, "last")  # stored unchanged
    with pytest.raises(TypeError):
        PoseStageClassifier(3)  # type: ignore[misc]  # keyword-only
    for call in (
        lambda: clf.predict_proba([TINY[0][0]]),
        lambda: clf.classify_recent(TINY[0][0]),
        lambda: clf.to_dict(),
    ):
        with pytest.raises(NotFittedError, match="not fitted"):
            call()
    assert not [a for a in vars(clf) if a.endswith("_")]
    assert clf.fit(TINY) is clf
    learned = {a for a in vars(clf) if a.endswith("_")}
    assert {"classes_", "vocabulary_", "word_log_prob_", "arm_log_prob_"} <= learned
    assert clf.classes_ == ["G", "R", "T"]
    with pytest.raises(ValueError, match="no labelled window"):
        PoseStageClassifier(train_window=9).fit(TINY)


def test_json_round_trip_gives_identical_probabilities(fitted, split, tmp_path):
    tests = [steps[: i + 1] for steps, _ in split[1] for i in range(1, len(steps))]
    path = fitted.save(tmp_path / "pose_stages.json")
    again = PoseStageClassifier.load(path)
    assert again.to_dict() == fitted.to_dict()
    assert np.array_equal(again.predict_proba(tests), fitted.predict_proba(tests))
    assert "pickle" not in path.read_text() and json.loads(path.read_text())["classes"]
    # a model of other bins is refused, not misread
    data = json.loads(path.read_text())
    data["features"]["tilted_deg"] = 7.0
    (tmp_path / "other.json").write_text(json.dumps(data))
    with pytest.raises(ModelMissing, match="refit"):
        PoseStageClassifier.load(tmp_path / "other.json")
    with pytest.raises(ModelMissing, match="learn fit"):
        PoseStageClassifier.load(tmp_path / "missing.json")


def test_the_maths_is_scikit_learns(fitted, split):
    """Words through MultinomialNB, the rest through CategoricalNB, one prior between them."""
    from sklearn.naive_bayes import CategoricalNB, MultinomialNB

    so_far, labels = fitted._windows(split[0], 3)
    X_words, X_arm = fitted._encode(so_far, 3)
    words = MultinomialNB().fit(X_words, labels)
    arm = CategoricalNB(min_categories=fitted._n_values()).fit(X_arm, labels)
    tests, _ = fitted._windows(split[1], 2)
    T_words, T_arm = fitted._encode(tests, 2)
    jll = (
        words.predict_joint_log_proba(T_words)
        + arm.predict_joint_log_proba(T_arm)
        - words.class_log_prior_
    )
    expected = np.exp(jll - jll.max(axis=1, keepdims=True))
    expected /= expected.sum(axis=1, keepdims=True)
    assert np.allclose(fitted.predict_proba(tests, window=2), expected)


def test_it_never_reads_the_objects_pose(tmp_path):
    """Two logs identical but for ``object_xyz`` give identical steps and stages."""
    source = CORPUS_DIR / "u03-key.jsonl"
    lines = source.read_text().splitlines()
    start = json.loads(lines[0])
    start["object_xyz"] = [0.1, 0.2, 0.05]
    moved = tmp_path / "moved.jsonl"
    moved.write_text("\n".join([json.dumps(start), *lines[1:]]) + "\n")
    a, b = steps_of(load_session(source)), steps_of(load_session(moved))
    assert a == b
    clf = PoseStageClassifier().fit(TINY)
    assert np.array_equal(clf.predict_proba([a]), clf.predict_proba([b]))


def test_a_translations_length_is_not_a_feature():
    """Eq. 1 makes a translation f x d, d the distance to the object: its length is the oracle's,
    so two steps that end in the same pose after moves of different lengths look the same."""
    clf = PoseStageClassifier(train_window=2).fit(TINY)
    end = _at(0.05)
    short = [CommandStep("TD", after=_at(0.1)), CommandStep("D", "more", _at(0.06), end)]
    long = [CommandStep("TD", after=_at(0.1)), CommandStep("D", "more", _at(0.14), end)]
    assert arm_state(short, 2) == arm_state(long, 2)
    assert np.array_equal(clf.predict_proba([short]), clf.predict_proba([long]))


def test_fitting_is_deterministic(split):
    a = PoseStageClassifier().fit(split[0]).to_dict()
    b = PoseStageClassifier().fit(list(split[0])).to_dict()
    assert a == b


def test_it_beats_the_codes_alone_on_held_out_sessions(fitted, split):
    train, test = split
    codes = StageClassifier(train_window=3, label="within").fit(
        [([s.primitive for s in steps], stages) for steps, stages in train]
    )
    paper = codes.score([([s.primitive for s in st], y) for st, y in test], test_window=2)
    ours = fitted.score(test, test_window=2)
    assert ours > paper + 0.05, (ours, paper)


def test_live_use_on_a_short_session(fitted):
    """The engine's call after each command: None until two commands, then (stage, p)."""
    session = load_session(CORPUS_DIR / "u01-key.jsonl")
    live: list[CommandStep] = []
    said = []
    for event in session.commands[:6]:
        result = ActionResult(
            ok=bool(event["ok"]),
            before=RobotState.from_dict(event["pose_before"]),
            after=RobotState.from_dict(event["pose_after"]),
        )
        live.append(CommandStep.from_result(event["primitive"], event["magnitude"], result))
        said.append(fitted.classify_recent(live, window=2))
    assert said[0] is None
    assert live == steps_of(session)[:6]  # what the dialogue has is what the log holds
    for stage, p in said[1:]:
        assert stage in fitted.classes_ and 0.25 < p <= 1.0
    # u01 orients first: its six commands are R, and so is what the arm knows
    assert [s for s, _ in said[1:]] == ["R"] * 5
    # a session logged without poses still gets a stage, from its words alone
    stage, p = fitted.classify_recent([CommandStep("D"), CommandStep("C")])
    assert stage == "G" and p > 0.5
