"""The paper's Phase II experiment: stage accuracy per train/test window, unfiltered and filtered.

What is run (paper III-B.4-5, Figs. 14-17, Table III; our reading where the text is silent):

- Ten batches: the sessions are shuffled by ``np.random.default_rng(seed)`` and split 2/3 to
  train, 1/3 to test, by session (60 -> 40/20, as the paper's 726/326 commands).
- For each training window 2..6 a :class:`StageClassifier` (MultinomialNB over window command
  counts) is fitted on the labelled windows of the training sessions; it is scored on every
  labelled window of each test width 2..5 of the test sessions. Accuracy is a fraction. Which
  windows are labelled is the *reading* (``label``, see ``assistant.learning.windows``):
  ``within``, the paper's (III-B.2: sessions segmented into stages, windows cut from inside one
  stage; a window that straddles a stage boundary is neither learned nor scored), or ``last``
  (every window, labelled by its last command's stage: what the engine meets live). The same
  reading is used to train and to test.
- *Filtered* (our reading of "the prediction algorithm ... used ... to filter only those
  commands that could be predicted with greater than 70% certainty to pass on to the NB
  classifier"): a Phase I pattern table is fitted on the same training sessions; the paper's
  predictor (t = 0.7) walks each test session with its own copy of that table, predicting each
  command and then learning it, as the intent engine's offline table does in a session (no
  test command is known before it is predicted, and nothing carries over between test
  sessions). A test window is passed to the classifier — and scored — only when its *last*
  command was predicted, with p > 0.7 (the paper's "greater than"), and the prediction was
  right. Why: the stage is asked for after each command, the window ending at it is what is
  classified, and a command "could be predicted" when the predictor got it; the share of
  windows that pass (coverage) is reported beside, since filtering trades coverage for
  accuracy. Two other readings are measured too: ``filtered_confident`` (predicted with
  p > 0.7, right or wrong) and ``filtered_frozen`` (right, but the training table never learns
  from the test session).
- Mean and SD (ddof 1) over the batches; paired two-tailed t-tests (``scipy.stats.ttest_rel``)
  pair, batch by batch, unfiltered with filtered accuracy for each (train, test) pair, and over
  all pairs and batches together (Table III's aggregate). A batch where no window passes the
  filter has no filtered accuracy and is left out of that pair's mean and test.
- Beside the paper's features, the ``recency`` encoding (counts + the last command) is scored
  unfiltered in the same batches (``recency`` in the CSV).
- Beyond the paper, the classifier that knows what the arm knows
  (:class:`~assistant.learning.pose_stages.PoseStageClassifier`: the window's codes and
  magnitudes, the arm's pose after it, the session so far; never the object's pose) is fitted
  on the same training sessions and windows and scored on the same test windows, unfiltered
  (``pose``) and with the paper's filter (``filtered_pose``, the windows ``filtered`` passes).
  Its steps are read from the study's session logs (``study.folder``); a session whose log
  cannot be found is scored from its codes alone (the features of its poses left out).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from assistant.learning import PaperPredictor, PatternTable, StageClassifier, labelled_windows
from assistant.learning.pose_stages import CommandStep, PoseStageClassifier, steps_of
from assistant.sessions.store import iter_session_files, load_session
from assistant.study.experiments.phase1 import paired_p
from assistant.study.experiments.study import Study, StudySession

_LOGGER = logging.getLogger(__name__)

TRAIN_WINDOWS: tuple[int, ...] = (2, 3, 4, 5, 6)
TEST_WINDOWS: tuple[int, ...] = (2, 3, 4, 5)
BATCHES = 10
FILTER_THRESHOLD = 0.7
VARIANTS: tuple[str, ...] = (
    "unfiltered",
    "filtered",
    "filtered_confident",
    "filtered_frozen",
    "recency",
    "pose",
    "filtered_pose",
)
POSE_VARIANTS: tuple[str, ...] = ("pose", "filtered_pose")
"""The classifier that knows the arm: unfiltered, and on the windows ``filtered`` passes."""
FILTERS: tuple[str, ...] = ("filtered", "filtered_confident", "filtered_frozen")


@dataclass(slots=True)
class Phase2Result:
    """Per (variant, train, test) the accuracy of each batch (nan: nothing to score)."""

    accuracy: dict[tuple[str, int, int], list[float]] = field(default_factory=dict)
    coverage: dict[tuple[str, int], list[float]] = field(default_factory=dict)
    """(filter reading, test window) -> share of test windows that pass, per batch."""
    splits: list[tuple[int, int]] = field(default_factory=list)
    """(train sessions, test sessions) of each batch."""
    label: str = "within"
    """The window reading (``within``: the paper's; ``last``)."""
    train_windows: tuple[int, ...] = TRAIN_WINDOWS
    test_windows: tuple[int, ...] = TEST_WINDOWS


def split_sessions(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A random 2/3-1/3 split of ``n`` session indices (40/20 of 60)."""
    order = rng.permutation(n)
    n_train = round(2 * n / 3)
    return order[:n_train], order[n_train:]


def predicted_commands(
    table: PatternTable, commands: Sequence[str], threshold: float, *, learn: bool = False
) -> tuple[list[bool], list[bool]]:
    """Per command: (predicted right with p > t, predicted with p > t).

    With ``learn`` a copy of ``table`` learns each command after it is predicted, as the intent
    engine's offline table does during a session; ``table`` itself is never changed.
    """
    predictor = PaperPredictor(
        table.copy() if learn else table, threshold=threshold, learn=learn, strict=True
    )
    predictor.reset()
    right: list[bool] = []
    confident: list[bool] = []
    for command in commands:
        guess = predictor.predict()
        confident.append(guess is not None)
        right.append(guess is not None and guess.command == command)
        predictor.observe(command)
    return right, confident


def _labelled(sessions: Sequence[StudySession]) -> list[tuple[tuple[str, ...], tuple]]:
    return [(s.commands, s.stages) for s in sessions]


def session_steps(study: Study, sessions: Sequence[StudySession]) -> list[list[CommandStep]]:
    """Each session's steps (commands with their magnitudes and poses) from its log in
    ``study.folder``; codes alone (poses unknown) for a session whose log is not found there."""
    paths: dict[str, list] = {}
    if study.folder is not None and study.folder.is_dir():
        for path in iter_session_files(study.folder):
            paths.setdefault(path.name, []).append(path)
    out: list[list[CommandStep]] = []
    for s in sessions:
        found = None
        for path in paths.get(s.source, []):
            steps = steps_of(load_session(path))
            if tuple(step.primitive for step in steps) == s.commands:
                found = steps
                break
        if found is None:
            _LOGGER.warning("no log of %s in %s: its poses are unknown", s.source, study.folder)
            found = [CommandStep(c) for c in s.commands]
        out.append(found)
    return out


def run_phase2(
    study: Study,
    *,
    seed: int = 0,
    batches: int = BATCHES,
    train_windows: Sequence[int] = TRAIN_WINDOWS,
    test_windows: Sequence[int] = TEST_WINDOWS,
    threshold: float = FILTER_THRESHOLD,
    label: str = "within",
) -> Phase2Result:
    """Run the ten batches (see the module docstring)."""
    sessions = [s for s in study.all_sessions() if any(x is not None for x in s.stages)]
    if len(sessions) < 3:
        raise ValueError(
            f"phase 2 needs at least 3 sessions with stage labels, got {len(sessions)}"
        )
    steps = session_steps(study, sessions)
    rng = np.random.default_rng(seed)
    result = Phase2Result(
        train_windows=tuple(train_windows), test_windows=tuple(test_windows), label=label
    )
    for _ in range(batches):
        train_idx, test_idx = split_sessions(len(sessions), rng)
        train = [sessions[i] for i in train_idx]
        test = [sessions[i] for i in test_idx]
        test_steps = [steps[i] for i in test_idx]
        result.splits.append((len(train), len(test)))
        tests = _test_sets(result, train, test, test_steps, test_windows, threshold, label)
        for w in train_windows:
            counts = _fit_stage_classifiers(train, w, label)
            pose = _fit_pose_classifier(train, [steps[i] for i in train_idx], w, label)
            for tw in test_windows:
                _score(result, w, tw, tests[tw], counts, pose)
    return result


@dataclass(slots=True)
class _TestSet:
    """The test windows of one width in one batch, as every variant scores them."""

    windows: list[tuple[str, ...]]
    labels: list[str]
    masks: dict[str, np.ndarray]
    """Filter reading -> which windows it passes."""
    steps: list[list[CommandStep]]
    """Each window's session so far (what the arm-knowing classifier reads)."""


def _test_sets(
    result: Phase2Result,
    train: Sequence[StudySession],
    test: Sequence[StudySession],
    test_steps: Sequence[list[CommandStep]],
    test_windows: Sequence[int],
    threshold: float,
    label: str,
) -> dict[int, _TestSet]:
    """The test windows of each width with their labels and filter flags, recording each
    filter's coverage in ``result``; the filters' pattern table is fitted on ``train`` alone, so
    no test command is known before it is predicted."""
    table = PatternTable().fit([s.commands for s in train])
    masks = [predicted_commands(table, s.commands, threshold, learn=True) for s in test]
    frozen = [predicted_commands(table, s.commands, threshold)[0] for s in test]
    tests: dict[int, _TestSet] = {}
    for tw in test_windows:
        tests[tw] = _test_set(test, test_steps, masks, frozen, tw, label)
        for reading, mask in tests[tw].masks.items():
            share = float(mask.mean()) if mask.size else math.nan
            result.coverage.setdefault((reading, tw), []).append(share)
    return tests


def _test_set(
    test: Sequence[StudySession],
    test_steps: Sequence[list[CommandStep]],
    masks: Sequence[tuple[list[bool], list[bool]]],
    frozen: Sequence[list[bool]],
    width: int,
    label: str,
) -> _TestSet:
    """The labelled windows of ``width`` of every test session, each flagged by whether each
    filter reading passes it: a window passes when its last command passed."""
    windows: list[tuple[str, ...]] = []
    labels: list[str] = []
    steps: list[list[CommandStep]] = []
    flags: dict[str, list[bool]] = {name: [] for name in FILTERS}
    for s, st, (ok, conf), still in zip(test, test_steps, masks, frozen, strict=True):
        w, y, ends = labelled_windows(s.commands, s.stages, width, label=label)
        windows += w
        labels += y
        steps += [st[: e + 1] for e in ends]  # each window's session so far
        flags["filtered"] += [ok[e] for e in ends]
        flags["filtered_confident"] += [conf[e] for e in ends]
        flags["filtered_frozen"] += [still[e] for e in ends]
    masks_tw = {name: np.asarray(v, bool) for name, v in flags.items()}
    return _TestSet(windows=windows, labels=labels, masks=masks_tw, steps=steps)


def _fit_stage_classifiers(
    train: Sequence[StudySession], window: int, label: str
) -> dict[str, StageClassifier | None]:
    """The paper's classifier (``counts``) and the ``recency`` one, fitted on ``train``'s
    windows of ``window``; None for one with no training window that long."""
    fitted: dict[str, StageClassifier | None] = {}
    for features in ("counts", "recency"):
        try:
            fitted[features] = StageClassifier(
                train_window=window, features=features, label=label
            ).fit(_labelled(train))
        except ValueError:
            fitted[features] = None  # no training window that long
    return fitted


def _fit_pose_classifier(
    train: Sequence[StudySession],
    train_steps: Sequence[list[CommandStep]],
    window: int,
    label: str,
) -> PoseStageClassifier | None:
    """The classifier that knows the arm, fitted on the same sessions and windows; None when
    there is no training window that long."""
    try:
        return PoseStageClassifier(train_window=window, label=label).fit(
            [(st, s.stages) for st, s in zip(train_steps, train, strict=True)]
        )
    except ValueError:
        return None


def _score(
    result: Phase2Result,
    w: int,
    tw: int,
    test: _TestSet,
    fitted: dict[str, StageClassifier | None],
    pose: PoseStageClassifier | None,
) -> None:
    """Add each variant's accuracy on ``test`` for the pair (``w``, ``tw``) to ``result``."""
    y = np.asarray(test.labels)
    posed = (
        None
        if pose is None or not test.windows
        else np.asarray(pose.predict(test.steps, window=tw))
    )
    for variant in VARIANTS:
        if variant in POSE_VARIANTS:
            mask = test.masks["filtered"] if variant == "filtered_pose" else None
            accuracy = _hits(posed, y, mask)
        else:
            clf = fitted["recency" if variant == "recency" else "counts"]
            accuracy = _accuracy(clf, test.windows, y, test.masks.get(variant))
        result.accuracy.setdefault((variant, w, tw), []).append(accuracy)


def _accuracy(clf: StageClassifier | None, windows: list, y: np.ndarray, mask) -> float:
    if clf is None or not windows:
        return math.nan
    if mask is not None:
        if not mask.any():
            return math.nan
        windows = [w for w, m in zip(windows, mask, strict=True) if m]
        y = y[mask]
    predicted = np.asarray(clf.predict(windows))
    return float(np.mean(predicted == y))


def _hits(predicted: np.ndarray | None, y: np.ndarray, mask) -> float:
    """The accuracy of ``predicted`` (every test window) on the windows ``mask`` passes."""
    if predicted is None:
        return math.nan
    if mask is not None:
        if not mask.any():
            return math.nan
        predicted, y = predicted[mask], y[mask]
    return float(np.mean(predicted == y))


def _mean_sd(values: Sequence[float]) -> tuple[float | None, float | None, int]:
    v = np.asarray([x for x in values if not math.isnan(x)], dtype=float)
    if v.size == 0:
        return None, None, 0
    sd = float(v.std(ddof=1)) if v.size > 1 else None
    return float(v.mean()), sd, int(v.size)


def rows(result: Phase2Result, variants: Sequence[str] = VARIANTS) -> list[dict[str, Any]]:
    """Mean/SD per (train, test, variant); with coverage and the paired p for filtered rows."""
    out = []
    for w in result.train_windows:
        for tw in result.test_windows:
            base = result.accuracy[("unfiltered", w, tw)]
            for variant in variants:
                values = result.accuracy[(variant, w, tw)]
                mean, sd, n = _mean_sd(values)
                row: dict[str, Any] = {
                    "train_window": w,
                    "test_window": tw,
                    "variant": variant,
                    "filtered": variant.startswith("filtered"),
                    "mean": mean,
                    "sd": sd,
                    "batches": n,
                    "coverage": None,
                    "p_value": None,
                }
                if variant != "unfiltered":
                    pairs = [
                        (a, b)
                        for a, b in zip(base, values, strict=True)
                        if not (math.isnan(a) or math.isnan(b))
                    ]
                    row["p_value"] = paired_p([a for a, _ in pairs], [b for _, b in pairs])
                if variant in FILTERS:
                    row["coverage"] = _mean_sd(result.coverage[(variant, tw)])[0]
                out.append(row)
    return out


def aggregate_test(result: Phase2Result, variant: str = "filtered") -> dict[str, Any]:
    """Table III's last line: unfiltered vs ``variant`` over every pair and batch."""
    a, b = [], []
    for w in result.train_windows:
        for tw in result.test_windows:
            for x, y in zip(
                result.accuracy[("unfiltered", w, tw)],
                result.accuracy[(variant, w, tw)],
                strict=True,
            ):
                if not (math.isnan(x) or math.isnan(y)):
                    a.append(x)
                    b.append(y)
    return {
        "variant": variant,
        "pairs": len(a),
        "unfiltered_mean": float(np.mean(a)) if a else None,
        "mean": float(np.mean(b)) if b else None,
        "p_value": paired_p(a, b),
    }


def figures(result: Phase2Result) -> list[dict[str, Any]]:
    """The ``--json`` form: per (train, test) window pair the paper's two methods
    (``unfiltered``, ``filtered``) and beside them the classifier that knows the arm (``pose``,
    ``filtered_pose``); ``variant`` says which."""
    keep = ("train_window", "test_window", "variant", "filtered", "mean", "sd")
    return [
        {k: r[k] for k in keep} for r in rows(result, ("unfiltered", "filtered", *POSE_VARIANTS))
    ]
