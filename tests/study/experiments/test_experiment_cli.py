"""``grasp-assistant experiment phase1|phase2`` end to end on a small folder of sessions."""

from __future__ import annotations

import argparse
import csv
import json

import pytest

from assistant.errors import AssistantError
from assistant.learning.synthetic import write_sessions
from assistant.study.corpus import GENERATOR_VERSION
from assistant.study.experiments import cli
from assistant.study.experiments.seeds import GeneratedCorpora


def _run(argv: list[str]) -> int:
    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    args = parser.parse_args(argv)
    return args.func(args)


def test_phase1_report_folder_and_json(study_dir, tmp_path, capsys):
    out = tmp_path / "p1"
    argv = ["experiment", "phase1", "--sessions", str(study_dir), "--out", str(out), "--json"]
    assert _run(argv) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["seeds"] == [2010]  # a fixed folder: phase 1 runs once
    (one,) = figures["per_seed"]
    assert len([r for r in one["scenarios"] if r["group"] is None]) == 4 * 6
    seed_dir = out / "seed-2010"
    for name in (
        "summary.md",
        "points.csv",
        "scenarios.csv",
        "baseline.csv",
        "fig10_all_users.png",
        "fig04-06_per_user_t0.7.png",
        "backoff_vs_paper.png",
    ):
        assert (seed_dir / name).stat().st_size > 0, name
    with open(seed_dir / "scenarios.csv") as f:
        assert len(list(csv.DictReader(f))) == len(one["scenarios"])
    assert "616" in (seed_dir / "summary.md").read_text()
    summary = (out / "summary.md").read_text()
    assert "Which findings reproduce" in summary and "scenario 4" in summary
    keys = {f["finding"] for f in figures["findings"][""]}
    assert {"s3_all_users", "s4_beginner", "baseline"} <= keys


def test_phase2_report_folder_and_json(study_dir, tmp_path, capsys):
    out = tmp_path / "p2"
    argv = ["experiment", "phase2", "--sessions", str(study_dir), "--out", str(out)]
    assert _run([*argv, "--seed", "3", "--seeds", "2", "--batches", "2", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["seeds"] == [3, 4]  # a fixed folder: the seeds reshuffle its batches
    assert set(figures["findings"]) == {"within", "last"}
    rows = figures["per_seed"][0]["within"]
    assert {(r["train_window"], r["test_window"]) for r in rows} == {
        (w, t) for w in range(2, 7) for t in range(2, 6)
    }
    assert {r["filtered"] for r in rows} == {False, True}
    assert figures["per_seed"][0]["within"] != figures["per_seed"][1]["within"]
    # issue 30, item 4: the classifier that knows the arm, printed beside the paper's
    cell = {(r["variant"], r["train_window"], r["test_window"]): r for r in rows}
    for variant in ("unfiltered", "filtered", "pose", "filtered_pose"):
        assert cell[(variant, 3, 2)]["mean"] is not None, variant
    across = {r["figure"]: r for r in figures["across_seeds"]}
    for variant in ("unfiltered", "pose", "filtered_pose"):
        row = across[f"within {variant} train 3 test 2: accuracy"]
        assert row["low"] <= row["mean"] <= row["high"]  # mean and 95 % interval over the seeds
    for reading in ("within", "last"):
        for tw in range(2, 6):
            assert (out / "seed-3" / reading / f"fig14-17_test_window_{tw}.png").exists()
            assert not (out / "seed-4" / reading / f"fig14-17_test_window_{tw}.png").exists()
        assert "Table III" in (out / "seed-4" / reading / "summary.md").read_text()
    summary = (out / "summary.md").read_text()
    assert "the paper's reading: windows inside one stage** (headline)" in summary
    assert _run([*argv, "--batches", "1", "--seeds", "1"]) == 0
    assert "report:" in capsys.readouterr().out


def _synthetic(seed: int, out):
    """A tiny corpus per seed (3 habitual users x 4 objects), standing in for the simulator."""
    write_sessions(out, n_users=3, seed=seed)


def test_phase1_seed_picks_the_corpus(tmp_path, monkeypatch, capsys):
    """Issue 19: ``experiment phase1 --seed`` was accepted and ignored."""
    source = GeneratedCorpora(
        cache_dir=tmp_path / "cache", committed=tmp_path / "none", generate=_synthetic
    )
    monkeypatch.setattr(cli, "_corpora", lambda: source)
    outputs = []
    for seed in (1, 2, 1):
        argv = ["experiment", "phase1", "--seed", str(seed), "--seeds", "1"]
        assert _run([*argv, "--out", str(tmp_path / f"p{seed}"), "--json"]) == 0
        outputs.append(json.loads(capsys.readouterr().out)["per_seed"])
    assert outputs[0] != outputs[1]
    assert outputs[0] == outputs[2]
    assert source.generated == [1, 2]  # the second run of seed 1 reused its cached corpus
    assert (tmp_path / "cache" / f"seed-1-v{GENERATOR_VERSION}" / "manifest.json").exists()


def test_bad_seeds_are_one_clear_error(study_dir):
    with pytest.raises(AssistantError, match="at least 1 seed"):
        _run(["experiment", "phase2", "--sessions", str(study_dir), "--seeds", "0"])


def test_bad_folders_are_one_clear_error(tmp_path):
    with pytest.raises(AssistantError, match="no such folder"):
        _run(["experiment", "phase1", "--sessions", str(tmp_path / "none")])
    (tmp_path / "empty").mkdir()
    with pytest.raises(AssistantError, match="no session logs"):
        _run(["experiment", "phase2", "--sessions", str(tmp_path / "empty")])
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "x.jsonl").write_text("not json\n")
    with pytest.raises(AssistantError, match="not a session log"):
        _run(["experiment", "phase1", "--sessions", str(tmp_path / "bad")])
