"""Phase II with what the arm knows: the stage from commands, magnitudes and the arm's pose.

The paper's classifier (``stages.StageClassifier``) sees only the primitive codes of a window. A
live session knows more about each command: its magnitude and the arm's pose before and after it.
:class:`PoseStageClassifier` is naive Bayes over what the session knows when a window ends:

- *words*, counted over the window as the paper's codes are (``MultinomialNB``), so any test
  width can be classified: each command's primitive code, its magnitude word, and its code marked
  with whether the gripper pointed down after it (``F@down``, ``F@tilted``): a translation made
  while still tilted means a turn is still to do, the mixed stage's mark;
- *the arm now*, after the window's last command (``CategoricalNB``, one binned value each): the
  tool's height above the table, its tilt from pointing down, the finger opening, and whether the
  fingers grip or hold something (``ARM_FEATURES``);
- *the session so far* (``CategoricalNB``): how many commands have been given, and the lowest the
  tool has been before the window (the arm's own memory of having been down near the table).

It never reads the object's pose, nor the distance to it. In particular the *length* of a
translation is not a feature: eq. 1 moves f x d with d the distance to the object
(``assistant.robot.motion``), so the length over the factor would be the oracle's distance; a
real arm has no oracle. The height is above the table, which the arm knows, not above the object.

Saved as JSON (counts and log-probabilities, never pickle). For live use,
:meth:`PoseStageClassifier.classify_recent` takes the session's :class:`CommandStep` list after
each command (``CommandStep.from_result`` builds one from what the dialogue has, ``steps_of``
from a session log); the intent engine calls it after each command (``SETTINGS["arm-aware"]``).
"""

from __future__ import annotations

import logging
from bisect import bisect_right
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from assistant.errors import NotFittedError
from assistant.learning.data import SessionLike
from assistant.learning.model_files import model_error, read_model, write_model
from assistant.learning.windows import labelled_windows
from assistant.robot.types import ActionResult, RobotState

_LOGGER = logging.getLogger(__name__)

FORMAT = "grasp-assistant/pose-stage-classifier"
FORMAT_VERSION = 1
POSE_STAGES_FILE = "pose_stages.json"

HEIGHT_EDGES_M: tuple[float, ...] = (0.006, 0.012, 0.02, 0.03, 0.05, 0.08, 0.12)
"""Height bands of the tool above the table, metres: finer near the table, where the approach
ends (1-2.5 cm above a flat object) and the grasp attempt goes down to the fingertips' height."""
TILTED_DEG = 5.0
"""A gripper this far or farther from pointing straight down counts as tilted."""
ARM_FEATURES: tuple[tuple[str, tuple[float, ...]], ...] = (
    ("height_m", HEIGHT_EDGES_M),
    ("tilt_deg", (TILTED_DEG, 15.0, 30.0)),
    ("opening_m", (0.01, 0.035)),
    ("grip", (1.0, 2.0)),
    ("commands", (4.0, 7.0, 11.0, 16.0, 22.0)),
    ("lowest_before_m", HEIGHT_EDGES_M),
)
"""Each categorical feature and its bin edges: a value v falls in bin k when
edges[k-1] <= v < edges[k]. The arm now: height (tool z above the table), tilt (|pitch + 90|,
degrees from pointing down), opening (between the finger pads), grip (0 none, 1 gripping,
2 holding). The session so far: commands (how many have been given, this one included),
lowest_before (the lowest tool height after any command before the window). Each feature has
one value more than its bins, "none": lowest_before's when no command came before the window
(the session's start; the other features never take it). A value that is not known because no
pose was logged is ``UNKNOWN`` and is left out (see ``arm_state``)."""
UNKNOWN = -1
"""A feature value not known (no pose logged): naive Bayes leaves that feature out, which is
summing it over all its values, rather than learn "unknown" as if it said something."""


@dataclass(frozen=True, slots=True)
class CommandStep:
    """One command as the live session knows it: what was said and what the arm did.

    The features read ``after`` (the arm once the command was carried out); ``before`` is kept so
    a step is the whole record (live, an autonomous move may come between two commands).
    """

    primitive: str
    """The primitive code ("F", "TD", "O", ...)."""
    magnitude: str = "default"
    """The magnitude word (``Magnitude`` values: very_small, default, more, a_lot, explicit)."""
    before: RobotState | None = None
    """The arm before the command; None when not logged."""
    after: RobotState | None = None
    """The arm after it (unchanged when the arm refused); None when not logged."""

    @classmethod
    def from_event(cls, event: Mapping[str, Any]) -> CommandStep:
        """From a logged ``command`` event (its ``pose_before``/``pose_after``; never the
        session's ``object_xyz``)."""
        before, after = event.get("pose_before"), event.get("pose_after")
        return cls(
            primitive=str(event["primitive"]),
            magnitude=str(event.get("magnitude") or "default"),
            before=None if before is None else RobotState.from_dict(before),
            after=None if after is None else RobotState.from_dict(after),
        )

    @classmethod
    def from_result(cls, primitive: str, magnitude: str, result: ActionResult) -> CommandStep:
        """From what the dialogue has once a command was executed (``ActionCompleted``)."""
        return cls(str(primitive), str(magnitude), result.before, result.after)


def steps_of(session: SessionLike) -> list[CommandStep]:
    """The steps of a loaded session log (``assistant.sessions.store.load_session``), one per
    ``command`` event, in order: the same commands as ``data.session_commands``."""
    return [CommandStep.from_event(c) for c in session.commands]


def _bin(value: float | None, edges: tuple[float, ...]) -> int:
    return UNKNOWN if value is None else bisect_right(edges, value)


def _tilt(state: RobotState) -> float:
    return abs(float(state.pitch_deg) + 90.0)


def arm_state(steps: Sequence[CommandStep], window: int) -> tuple[int, ...]:
    """The categorical values (``ARM_FEATURES`` order) when the last of ``steps`` was given and
    the window is its last ``window`` steps.

    >>> home = RobotState((0.0,) * 5, (0.3, 0.0, 0.16), -45.0, 0.0, 0.06)
    >>> arm_state([CommandStep("RR", after=home)], 1)  # high, tilted, open, nothing held, none
    (7, 3, 2, 0, 0, 8)
    >>> arm_state([CommandStep("F", after=home), CommandStep("D")], 1)  # no pose logged for D
    (-1, -1, -1, -1, 0, 7)
    """
    state = steps[-1].after if steps else None
    earlier = steps[: len(steps) - window]
    heights = [s.after.tool_xyz[2] for s in earlier if s.after is not None]
    if state is None:
        now: list[float | None] = [None] * 4
    else:
        grip = 2.0 if state.holding is not None else 1.0 if state.gripping is not None else 0.0
        now = [float(state.tool_xyz[2]), _tilt(state), float(state.opening_m), grip]
    values = [*now, float(len(steps)), float(min(heights)) if heights else None]
    out = [_bin(v, edges) for v, (_, edges) in zip(values, ARM_FEATURES, strict=True)]
    if not earlier:
        out[-1] = len(HEIGHT_EDGES_M) + 1  # "none": nothing came before the window
    return tuple(out)


def _words(step: CommandStep) -> list[str]:
    words = [step.primitive, f"magnitude:{step.magnitude}"]
    if step.after is not None:
        words.append(f"{step.primitive}@{'tilted' if _tilt(step.after) >= TILTED_DEG else 'down'}")
    return words


def _feature_spec() -> dict[str, Any]:
    """The features as saved with a model, so a model of other bins is refused, not misread."""
    return {
        "tilted_deg": TILTED_DEG,
        "categorical": [[name, list(edges)] for name, edges in ARM_FEATURES],
    }


LabelledSteps = tuple[Sequence[CommandStep], Sequence[str | None]]
"""One session: its steps and the stage of each (the ground truth; never a feature)."""


class PoseStageClassifier:
    """Naive Bayes over a window's words, the arm now and the session so far; gives the stage.

    What is classified is a *session so far* (its steps up to the window's last command) and a
    window width: the window is its last ``window`` steps, the history the ones before.

    Args:
        train_window: width of the training windows (the paper's 2..6; 3 recommended).
        alpha: additive (Laplace) smoothing of both parts.
        label: which windows are learned (``windows.LABELS``): ``"within"`` (the paper's
            reading: windows inside one stage), ``"last"`` or ``"majority"``.

    Learned attributes: ``classes_``, ``vocabulary_`` (word -> column), ``class_count_``,
    ``class_log_prior_``, ``word_count_``, ``word_log_prob_`` (classes x words),
    ``arm_count_`` / ``arm_log_prob_`` (per ``ARM_FEATURES`` entry, classes x values).
    """

    def __init__(self, *, train_window: int = 3, alpha: float = 1.0, label: str = "within"):
        self.train_window = train_window
        self.alpha = alpha
        self.label = label

    # -- features ---------------------------------------------------------------------------

    def _encode(
        self, sessions: Sequence[Sequence[CommandStep]], window: int
    ) -> tuple[np.ndarray, np.ndarray]:
        vocabulary = self.vocabulary_
        words = np.zeros((len(sessions), len(vocabulary)), dtype=np.float64)
        arm = np.zeros((len(sessions), len(ARM_FEATURES)), dtype=np.int64)
        for row, steps in enumerate(sessions):
            for step in steps[len(steps) - window :]:
                for word in _words(step):
                    column = vocabulary.get(word)
                    if column is not None:
                        words[row, column] += 1.0
            arm[row] = arm_state(steps, window)
        return words, arm

    def _windows(
        self, sessions: Iterable[LabelledSteps], width: int
    ) -> tuple[list[Sequence[CommandStep]], list[str]]:
        """Each labelled window of ``width`` as its session so far, with its label."""
        so_far: list[Sequence[CommandStep]] = []
        labels: list[str] = []
        for steps, stages in sessions:
            primitives = [s.primitive for s in steps]
            _, y, ends = labelled_windows(primitives, stages, width, label=self.label)
            so_far += [steps[: e + 1] for e in ends]
            labels += y
        return so_far, labels

    @staticmethod
    def _n_values() -> np.ndarray:
        """Values per categorical feature: its bins and "none"."""
        return np.asarray([len(edges) + 2 for _, edges in ARM_FEATURES])

    # -- learning ---------------------------------------------------------------------------

    def fit(self, sessions: Iterable[LabelledSteps]) -> PoseStageClassifier:
        """Learn from labelled sessions, cut into windows of ``train_window`` steps.

        Raises:
            ValueError: a bad parameter, or no labelled window to learn from.
        """
        from sklearn.naive_bayes import CategoricalNB, MultinomialNB

        if self.train_window < 1:
            raise ValueError(f"expected train_window >= 1, actually: {self.train_window!r}")
        so_far, labels = self._windows(sessions, self.train_window)
        if not so_far:
            raise ValueError(
                f"no labelled window of {self.train_window} commands to learn stages from"
            )
        w = self.train_window
        tokens = sorted({word for s in so_far for step in s[len(s) - w :] for word in _words(step)})
        self.vocabulary_ = {word: i for i, word in enumerate(tokens)}
        X_words, X_arm = self._encode(so_far, w)
        y = np.asarray(labels)
        words = MultinomialNB(alpha=self.alpha).fit(X_words, y)
        self.classes_ = [str(c) for c in words.classes_]
        self.class_count_ = words.class_count_
        self.class_log_prior_ = words.class_log_prior_
        self.word_count_ = words.feature_count_
        self.word_log_prob_ = words.feature_log_prob_
        # Each categorical feature learns from the windows where it is known (UNKNOWN: no pose).
        self.arm_count_, self.arm_log_prob_ = [], []
        for f, n in enumerate(self._n_values()):
            known = X_arm[:, f] != UNKNOWN
            if known.any():
                arm = CategoricalNB(alpha=self.alpha, min_categories=[n]).partial_fit(
                    X_arm[known, f : f + 1], y[known], classes=words.classes_
                )
                counts, log_prob = arm.category_count_[0], arm.feature_log_prob_[0]
            else:  # never known: every value equally likely in every stage
                counts = np.zeros((len(self.classes_), n))
                log_prob = np.full((len(self.classes_), n), -np.log(n))
            self.arm_count_.append(np.asarray(counts, dtype=np.float64))
            self.arm_log_prob_.append(np.asarray(log_prob, dtype=np.float64))
        return self

    def _check_fitted(self) -> None:
        if not hasattr(self, "word_log_prob_"):
            raise NotFittedError(
                "this PoseStageClassifier is not fitted yet; call fit(sessions) or load(path) first"
            )

    # -- classifying ------------------------------------------------------------------------

    def predict_proba(
        self, sessions: Sequence[Sequence[CommandStep]], *, window: int = 2
    ) -> np.ndarray:
        """P(stage | the last ``window`` steps and the arm), one row per session so far (each
        at least ``window`` steps long), columns in ``classes_`` order."""
        self._check_fitted()
        if window < 1:
            raise ValueError(f"expected window >= 1, actually: {window!r}")
        if not sessions:
            return np.zeros((0, len(self.classes_)))
        short = [len(s) for s in sessions if len(s) < window]
        if short:
            raise ValueError(f"expected at least {window} steps, actually: {short[0]}")
        X_words, X_arm = self._encode(sessions, window)
        jll = X_words @ self.word_log_prob_.T + self.class_log_prior_
        for f, log_prob in enumerate(self.arm_log_prob_):
            known = X_arm[:, f] != UNKNOWN
            jll[known] += log_prob[:, X_arm[known, f]].T
        jll -= jll.max(axis=1, keepdims=True)
        p = np.exp(jll)
        return p / p.sum(axis=1, keepdims=True)

    def predict(self, sessions: Sequence[Sequence[CommandStep]], *, window: int = 2) -> list[str]:
        """The most probable stage of each session so far (see :meth:`predict_proba`)."""
        proba = self.predict_proba(sessions, window=window)
        return [self.classes_[i] for i in np.argmax(proba, axis=1)]

    def classify_recent(
        self, steps: Sequence[CommandStep], *, window: int = 2
    ) -> tuple[str, float] | None:
        """The stage of a live session now, from its steps so far (oldest first) and its last
        ``window`` commands (the paper's test window, 2).

        Returns:
            (stage, probability), or None while fewer than ``window`` commands were given.
        """
        self._check_fitted()
        if len(steps) < max(window, 1):
            return None
        p = self.predict_proba([steps], window=window)[0]
        best = int(np.argmax(p))
        return self.classes_[best], float(p[best])

    def score(self, sessions: Iterable[LabelledSteps], test_window: int) -> float:
        """Accuracy on every labelled window of ``test_window`` steps of ``sessions``."""
        so_far, labels = self._windows(sessions, test_window)
        if not so_far:
            raise ValueError(f"no labelled window of {test_window} commands to score")
        predicted = self.predict(so_far, window=test_window)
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
                "label": self.label,
            },
            "features": _feature_spec(),
            "classes": self.classes_,
            "vocabulary": sorted(self.vocabulary_, key=self.vocabulary_.__getitem__),
            "class_count": self.class_count_.tolist(),
            "class_log_prior": self.class_log_prior_.tolist(),
            "word_count": self.word_count_.tolist(),
            "word_log_prob": self.word_log_prob_.tolist(),
            "arm_count": [c.tolist() for c in self.arm_count_],
            "arm_log_prob": [p.tolist() for p in self.arm_log_prob_],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PoseStageClassifier:
        if data.get("format") != FORMAT:
            raise ValueError(f"expected a {FORMAT!r} document, actually: {data.get('format')!r}")
        if data.get("features") != _feature_spec():
            raise ValueError(
                f"its features {data.get('features')!r} are not this version's "
                f"{_feature_spec()!r}; refit with 'grasp-assistant learn fit'"
            )
        clf = cls(**data["params"])
        clf.vocabulary_ = {w: i for i, w in enumerate(data["vocabulary"])}
        clf.classes_ = [str(c) for c in data["classes"]]

        def array(key: str) -> np.ndarray:
            return np.asarray(data[key], dtype=np.float64)

        clf.class_count_ = array("class_count")
        clf.class_log_prior_ = array("class_log_prior")
        clf.word_count_ = array("word_count")
        clf.word_log_prob_ = array("word_log_prob")
        clf.arm_count_ = [np.asarray(c, dtype=np.float64) for c in data["arm_count"]]
        clf.arm_log_prob_ = [np.asarray(p, dtype=np.float64) for p in data["arm_log_prob"]]
        return clf

    def save(self, path: Path | str) -> Path:
        """Write the classifier as JSON (never pickle); returns the path."""
        path = write_model(path, self.to_dict())
        _LOGGER.info("pose stage classifier saved to %s", path)
        return path

    @classmethod
    def load(cls, path: Path | str) -> PoseStageClassifier:
        """Read a classifier written by :meth:`save`.

        Raises:
            ModelMissing: the file does not exist or is not a pose stage classifier.
        """
        data = read_model(path, "pose stage classifier")
        try:
            return cls.from_dict(data)
        except (ValueError, KeyError, TypeError) as e:
            raise model_error(path, "pose stage classifier", e) from e

    def __repr__(self) -> str:
        return (
            f"PoseStageClassifier(train_window={self.train_window}, alpha={self.alpha}, "
            f"label={self.label!r})"
        )
