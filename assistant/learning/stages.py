"""Phase II's stage classifier: naive Bayes over sliding command windows (paper III-B).

A window is encoded as features over the command vocabulary and classified into a grasping
stage (R orient/rotate, T approach/translate, G grasp attempt, M mixed) by scikit-learn's
``MultinomialNB``. Training uses windows of one width (the paper's training window, 2..6); any
width can be classified (the test window, 2..5), because the features do not depend on it:

- ``features="counts"`` (the paper's reading, the default): how many times each command occurs.
- ``features="recency"``: the counts plus a one-hot of the window's last command, so the most
  recent command weighs in twice; measured beside the default, never replacing it.

Saved as JSON (counts and log-probabilities, never pickle); loading rebuilds the same
``MultinomialNB`` by its fitted attributes, and single windows are scored with the same maths in
plain numpy so the intent engine stays fast.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from assistant.errors import NotFittedError
from assistant.learning.model_files import model_error, read_model, write_model
from assistant.learning.windows import labelled_windows

_LOGGER = logging.getLogger(__name__)

FEATURES: tuple[str, ...] = ("counts", "recency")
FORMAT = "grasp-assistant/stage-classifier"
FORMAT_VERSION = 1

LabelledSequence = tuple[Sequence[str], Sequence[str | None]]
"""One session for Phase II: its commands and the stage of each."""


class StageClassifier:
    """Naive Bayes over command windows; classifies the grasping stage.

    Args:
        train_window: width of the training windows (the paper's 2..6).
        alpha: additive smoothing of ``MultinomialNB``.
        features: ``"counts"`` (default, the paper's) or ``"recency"`` (see the module docstring).
        label: which windows are learned and how they are labelled (``windows.LABELS``):
            ``"within"`` (the paper's reading: windows inside one stage), ``"last"`` (every
            window, labelled by its last command's stage) or ``"majority"``.

    Learned attributes: ``classes_`` (stage codes), ``vocabulary_`` (command -> column),
    ``class_count_``, ``feature_count_``, ``class_log_prior_``, ``feature_log_prob_``.
    """

    def __init__(
        self,
        *,
        train_window: int = 3,
        alpha: float = 1.0,
        features: str = "counts",
        label: str = "last",
    ):
        self.train_window = train_window
        self.alpha = alpha
        self.features = features
        self.label = label

    def _encode(self, windows: Sequence[Sequence[str]]) -> np.ndarray:
        vocabulary = self.vocabulary_
        n = len(vocabulary)
        width = 2 * n if self.features == "recency" else n
        X = np.zeros((len(windows), width), dtype=np.float64)
        for row, window in enumerate(windows):
            for command in window:
                column = vocabulary.get(command)
                if column is not None:
                    X[row, column] += 1.0
            if self.features == "recency" and window:
                column = vocabulary.get(window[-1])
                if column is not None:
                    X[row, n + column] += 1.0
        return X

    def fit(self, sequences: Iterable[LabelledSequence]) -> StageClassifier:
        """Learn from labelled sessions, cut into windows of ``train_window`` commands.

        Raises:
            ValueError: a bad parameter, or no labelled window to learn from.
        """
        from sklearn.naive_bayes import MultinomialNB

        if self.features not in FEATURES:
            raise ValueError(f"expected features in {FEATURES}, actually: {self.features!r}")
        if self.train_window < 1:
            raise ValueError(f"expected train_window >= 1, actually: {self.train_window!r}")
        windows: list[tuple[str, ...]] = []
        labels: list[str] = []
        for commands, stages in sequences:
            w, y, _ = labelled_windows(commands, stages, self.train_window, label=self.label)
            windows.extend(w)
            labels.extend(y)
        if not windows:
            raise ValueError(
                f"no labelled window of {self.train_window} commands to learn stages from"
            )
        tokens = sorted({c for w in windows for c in w})
        self.vocabulary_ = {c: i for i, c in enumerate(tokens)}
        model = MultinomialNB(alpha=self.alpha)
        model.fit(self._encode(windows), np.asarray(labels))
        self._set_model(model)
        return self

    def _set_model(self, model: Any) -> None:
        self.model_ = model
        self.classes_ = [str(c) for c in model.classes_]
        self.class_count_ = model.class_count_
        self.feature_count_ = model.feature_count_
        self.class_log_prior_ = model.class_log_prior_
        self.feature_log_prob_ = model.feature_log_prob_

    def _check_fitted(self) -> None:
        if not hasattr(self, "model_"):
            raise NotFittedError(
                "this StageClassifier is not fitted yet; call fit(sessions) or load(path) first"
            )

    def predict(self, windows: Sequence[Sequence[str]]) -> list[str]:
        """The stage of each window (scikit-learn's ``predict``)."""
        self._check_fitted()
        if not windows:
            return []
        return [str(s) for s in self.model_.predict(self._encode(windows))]

    def predict_proba(self, windows: Sequence[Sequence[str]]) -> np.ndarray:
        """P(stage | window), one row per window, columns in ``classes_`` order."""
        self._check_fitted()
        return self.model_.predict_proba(self._encode(windows))

    def classify(self, window: Sequence[str]) -> tuple[str, float]:
        """The most probable stage of one window and its probability (fast path, numpy only)."""
        self._check_fitted()
        x = self._encode([window])[0]
        jll = self.feature_log_prob_ @ x + self.class_log_prior_
        jll = jll - jll.max()
        p = np.exp(jll)
        p /= p.sum()
        best = int(np.argmax(p))
        return self.classes_[best], float(p[best])

    def score(self, sequences: Iterable[LabelledSequence], test_window: int) -> float:
        """Accuracy on every labelled window of ``test_window`` commands of ``sequences``."""
        windows: list[tuple[str, ...]] = []
        labels: list[str] = []
        for commands, stages in sequences:
            w, y, _ = labelled_windows(commands, stages, test_window, label=self.label)
            windows.extend(w)
            labels.extend(y)
        if not windows:
            raise ValueError(f"no labelled window of {test_window} commands to score")
        predicted = self.predict(windows)
        return sum(p == y for p, y in zip(predicted, labels, strict=True)) / len(labels)

    # -- saving -----------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        self._check_fitted()
        return {
            "format": FORMAT,
            "version": FORMAT_VERSION,
            "params": {
                "train_window": self.train_window,
                "alpha": self.alpha,
                "features": self.features,
                "label": self.label,
            },
            "classes": self.classes_,
            "vocabulary": sorted(self.vocabulary_, key=self.vocabulary_.__getitem__),
            "class_count": self.class_count_.tolist(),
            "feature_count": self.feature_count_.tolist(),
            "class_log_prior": self.class_log_prior_.tolist(),
            "feature_log_prob": self.feature_log_prob_.tolist(),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> StageClassifier:
        from sklearn.naive_bayes import MultinomialNB

        if data.get("format") != FORMAT:
            raise ValueError(f"expected a {FORMAT!r} document, actually: {data.get('format')!r}")
        clf = cls(**data["params"])
        clf.vocabulary_ = {c: i for i, c in enumerate(data["vocabulary"])}
        model = MultinomialNB(alpha=clf.alpha)
        model.classes_ = np.asarray(data["classes"])
        model.class_count_ = np.asarray(data["class_count"], dtype=np.float64)
        model.feature_count_ = np.asarray(data["feature_count"], dtype=np.float64)
        model.class_log_prior_ = np.asarray(data["class_log_prior"], dtype=np.float64)
        model.feature_log_prob_ = np.asarray(data["feature_log_prob"], dtype=np.float64)
        model.n_features_in_ = model.feature_count_.shape[1]
        clf._set_model(model)
        return clf

    def save(self, path: Path | str) -> Path:
        """Write the classifier as JSON (never pickle); returns the path."""
        path = write_model(path, self.to_dict())
        _LOGGER.info("stage classifier saved to %s", path)
        return path

    @classmethod
    def load(cls, path: Path | str) -> StageClassifier:
        """Read a classifier written by :meth:`save`.

        Raises:
            ModelMissing: the file does not exist or is not a stage classifier.
        """
        data = read_model(path, "stage classifier")
        try:
            return cls.from_dict(data)
        except (ValueError, KeyError, TypeError) as e:
            raise model_error(path, "stage classifier", e) from e

    def __repr__(self) -> str:
        return (
            f"StageClassifier(train_window={self.train_window}, alpha={self.alpha}, "
            f"features={self.features!r}, label={self.label!r})"
        )
