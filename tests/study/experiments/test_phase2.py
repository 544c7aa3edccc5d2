"""Phase II experiment: batches, window pairs, the filter, mean/SD and the paired tests."""

from __future__ import annotations

import math

import numpy as np
import pytest

from assistant.learning import PatternTable
from assistant.study.experiments import phase2
from assistant.study.experiments.study import load_study


@pytest.fixture(scope="module")
def result(study_dir):
    return phase2.run_phase2(load_study(study_dir), seed=0, batches=3)


def test_split_is_two_thirds_by_session_and_seeded():
    a = phase2.split_sessions(60, np.random.default_rng(5))
    b = phase2.split_sessions(60, np.random.default_rng(5))
    assert len(a[0]) == 40 and len(a[1]) == 20
    assert not set(a[0]) & set(a[1])
    assert (a[0] == b[0]).all()


def test_filter_flags_right_and_confident_predictions():
    table = PatternTable().fit([list("DDF"), list("DDF"), list("DDB")])  # P(F | DD) = 2/3
    right, confident = phase2.predicted_commands(table, list("DDFDDB"), 0.6)
    # F predicted after DD; DDF has no next; DDFD is missing -> cleared; the second D starts
    # a new C, too short to predict B.
    assert confident == [False, False, True, False, False, False]
    assert right == [False, False, True, False, False, False]
    right, confident = phase2.predicted_commands(table, list("DDB"), 0.6)
    assert confident == [False, False, True] and right == [False, False, False]
    right, confident = phase2.predicted_commands(table, list("DDF"), 0.7)
    assert not any(confident)


def test_every_window_pair_and_variant(result):
    assert result.splits == [(16, 8)] * 3
    rows = phase2.rows(result)
    assert len(rows) == 5 * 4 * len(phase2.VARIANTS)
    for r in rows:
        if r["mean"] is not None:
            assert 0.0 <= r["mean"] <= 1.0
    unf = next(
        r
        for r in rows
        if (r["train_window"], r["test_window"], r["variant"]) == (3, 2, "unfiltered")
    )
    values = result.accuracy[("unfiltered", 3, 2)]
    assert unf["mean"] == pytest.approx(np.mean(values))
    assert unf["sd"] == pytest.approx(np.std(values, ddof=1))
    filtered = next(
        r for r in rows if (r["train_window"], r["test_window"], r["variant"]) == (3, 2, "filtered")
    )
    assert 0.0 < filtered["coverage"] < 1.0
    assert filtered["p_value"] is None or 0.0 <= filtered["p_value"] <= 1.0


def test_filtered_windows_are_classified_better_on_habitual_streams(result):
    agg = phase2.aggregate_test(result, "filtered")
    assert agg["pairs"] > 0 and agg["mean"] > agg["unfiltered_mean"]


def test_json_figures(result):
    figures = phase2.figures(result)
    assert len(figures) == 5 * 4 * 4
    assert set(figures[0]) == {"train_window", "test_window", "variant", "filtered", "mean", "sd"}
    assert {f["variant"] for f in figures} == {"unfiltered", "filtered", "pose", "filtered_pose"}
    assert all(f["filtered"] == f["variant"].startswith("filtered") for f in figures)
    assert all(f["mean"] is None or not math.isnan(f["mean"]) for f in figures)


@pytest.fixture(scope="module")
def posed(tmp_path_factory):
    """A third of the committed corpus (users u01..u05, real poses) and its Phase II, 2 batches."""
    import shutil

    from assistant.paths import CORPUS_DIR

    folder = tmp_path_factory.mktemp("posed")
    for path in sorted(CORPUS_DIR.glob("u0[1-5]-*.jsonl")):
        shutil.copy(path, folder / path.name)
    study = load_study(folder)
    return study, phase2.run_phase2(study, seed=0, batches=2, train_windows=(3,))


def test_the_arm_knowing_classifier_is_scored_beside_the_papers(posed):
    """Issue 30, item 4: the same batches and test windows, with the arm's pose; better."""
    study, result = posed
    steps = phase2.session_steps(study, study.all_sessions())
    assert all(s.after is not None for st in steps for s in st)  # read from the logs
    rows = {(r["variant"], r["test_window"]): r for r in phase2.rows(result)}
    for tw in (2, 3, 4, 5):
        assert rows[("pose", tw)]["batches"] == 2
        assert rows[("pose", tw)]["p_value"] is not None  # paired with the paper's, batch by batch
    assert rows[("pose", 2)]["mean"] > rows[("unfiltered", 2)]["mean"] + 0.05
    assert rows[("filtered_pose", 2)]["filtered"] and not rows[("pose", 2)]["filtered"]


def test_the_pose_reading_is_seeded(posed):
    study, result = posed
    again = phase2.run_phase2(study, seed=0, batches=2, train_windows=(3,))
    assert again.accuracy[("pose", 3, 2)] == result.accuracy[("pose", 3, 2)]
    other = phase2.run_phase2(study, seed=1, batches=2, train_windows=(3,))
    assert other.accuracy[("pose", 3, 2)] != result.accuracy[("pose", 3, 2)]


def test_sessions_without_poses_are_scored_from_their_words(result):
    """The synthetic folder logs no pose: the classifier still scores it, from its words."""
    values = result.accuracy[("pose", 3, 2)]
    assert all(0.0 < v <= 1.0 for v in values)


def test_same_seed_same_figures(study_dir, result):
    again = phase2.run_phase2(load_study(study_dir), seed=0, batches=3)
    assert phase2.figures(again) == phase2.figures(result)
    other = phase2.run_phase2(load_study(study_dir), seed=1, batches=3)
    assert phase2.figures(other) != phase2.figures(result)


def test_windows_straddling_a_stage_are_excluded_in_the_papers_reading():
    """Issue 19: the paper cuts windows from inside one stage; a straddling one is dropped."""
    from assistant.learning import labelled_windows

    commands = ["TD", "RL", "F", "F", "L", "O", "C"]
    stages = ["R", "R", "T", "T", "T", "G", "G"]
    windows, labels, ends = labelled_windows(commands, stages, 3, label="within")
    assert windows == [("F", "F", "L")] and labels == ["T"] and ends == [4]
    windows, labels, _ = labelled_windows(commands, stages, 2, label="within")
    assert labels == ["R", "T", "T", "G"]
    assert ("RL", "F") not in windows and ("L", "O") not in windows
    # today's reading keeps every window, labelled by its last command
    windows, labels, _ = labelled_windows(commands, stages, 3, label="last")
    assert len(windows) == 5 and labels[0] == "T"  # (TD, RL, F) straddles R and T


def test_the_papers_reading_scores_fewer_windows_than_the_last_command_reading(study_dir):
    study = load_study(study_dir)
    within = phase2.run_phase2(study, seed=0, batches=1, label="within")
    last = phase2.run_phase2(study, seed=0, batches=1, label="last")
    assert within.label == "within" and last.label == "last"
    # every scored window lies inside one stage: with equal splits, coverage of the filter is
    # measured over fewer windows, so the two readings differ
    assert within.accuracy != last.accuracy
