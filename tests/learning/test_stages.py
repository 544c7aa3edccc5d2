"""Phase II: sliding windows, their labels, naive Bayes on a tiny labelled set, JSON round trip."""

from __future__ import annotations

import numpy as np
import pytest

from assistant.errors import ModelMissing, NotFittedError
from assistant.learning.stages import StageClassifier
from assistant.learning.windows import labelled_windows, sliding_windows, window_label

# R = rotations, T = translations, G = open/close: a tiny set a person can check by eye.
TINY = [
    (["TD", "RL", "F", "F", "D", "D", "O", "C"], ["R", "R", "T", "T", "T", "T", "G", "G"]),
    (["RL", "TD", "F", "D", "D", "F", "O", "C"], ["R", "R", "T", "T", "T", "T", "G", "G"]),
    (["TD", "F", "F", "D", "O", "D", "C", "U"], ["R", "T", "T", "T", "G", "G", "G", "G"]),
]


def test_the_papers_123456_example():
    assert ["".join(w) for w in sliding_windows("123456", 2)] == ["12", "23", "34", "45", "56"]
    assert ["".join(w) for w in sliding_windows("123456", 3)] == ["123", "234", "345", "456"]
    assert sliding_windows("123", 4) == []
    with pytest.raises(ValueError, match="width"):
        sliding_windows("123", 0)


def test_window_labels_and_unknown_stages():
    windows, labels, ends = labelled_windows(["F", "F", "D", "O"], ["T", None, "T", "G"], 2)
    # ("F", "F") ends on an unlabelled command and is dropped
    assert windows == [("F", "D"), ("D", "O")]
    assert labels == ["T", "G"]
    assert ends == [2, 3]
    with pytest.raises(ValueError, match="one stage per command"):
        labelled_windows(["F"], [], 1)


def test_labels_last_and_majority():
    assert window_label(["T", "T", "G"]) == "G"
    assert window_label(["T", "T", "G"], label="majority") == "T"
    assert window_label(["T", "G"], label="majority") == "G"  # a tie goes to the latest
    assert window_label([None, None], label="majority") is None
    with pytest.raises(ValueError, match="label"):
        window_label(["T"], label="first")


def test_naive_bayes_on_a_tiny_labelled_set():
    clf = StageClassifier(train_window=2).fit(TINY)
    assert clf.classes_ == ["G", "R", "T"]
    assert clf.predict([("F", "D"), ("TD", "RL"), ("O", "C")]) == ["T", "R", "G"]
    # any test width works: the features are command counts
    assert clf.predict([("F", "F", "D", "D")]) == ["T"]
    stage, p = clf.classify(("D", "D", "F"))
    assert stage == "T" and 0.5 < p <= 1.0
    assert clf.score(TINY, test_window=2) > 0.8
    # the numpy fast path is scikit-learn's maths
    proba = clf.predict_proba([("D", "D", "F")])[0]
    assert p == pytest.approx(float(proba.max()))


def test_recency_features_are_measured_beside_counts():
    clf = StageClassifier(train_window=3, features="recency").fit(TINY)
    assert clf.feature_count_.shape[1] == 2 * len(clf.vocabulary_)
    assert clf.predict([("F", "F", "D")]) == ["T"]
    with pytest.raises(ValueError, match="features"):
        StageClassifier(features="bigrams").fit(TINY)


def test_json_round_trip_and_errors(tmp_path):
    clf = StageClassifier(train_window=3).fit(TINY)
    path = clf.save(tmp_path / "stages.json")
    again = StageClassifier.load(path)
    windows = [("F", "D", "D"), ("RL", "TD", "F"), ("O", "D", "C"), ("X", "Y", "Z")]
    assert again.predict(windows) == clf.predict(windows)
    np.testing.assert_allclose(again.predict_proba(windows), clf.predict_proba(windows))
    assert "pickle" not in path.read_text()
    with pytest.raises(NotFittedError, match="not fitted"):
        StageClassifier().predict([("F", "D")])
    with pytest.raises(ModelMissing, match="learn fit"):
        StageClassifier.load(tmp_path / "none.json")
    with pytest.raises(ValueError, match="no labelled window"):
        StageClassifier(train_window=9).fit(TINY)
