"""``grasp-assistant experiment phase1|phase2`` end to end on a small folder of sessions."""

from __future__ import annotations

import argparse
import csv
import json

import pytest

from assistant.errors import AssistantError
from assistant.study.experiments import cli


def _run(argv: list[str]) -> int:
    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    args = parser.parse_args(argv)
    return args.func(args)


def test_phase1_report_folder_and_json(study_dir, tmp_path, capsys):
    out = tmp_path / "p1"
    assert (
        _run(["experiment", "phase1", "--sessions", str(study_dir), "--out", str(out), "--json"])
        == 0
    )
    figures = json.loads(capsys.readouterr().out)
    assert len([r for r in figures["scenarios"] if r["group"] is None]) == 4 * 6
    for name in (
        "summary.md",
        "points.csv",
        "scenarios.csv",
        "baseline.csv",
        "fig10_all_users.png",
        "fig04-06_per_user_t0.7.png",
        "backoff_vs_paper.png",
    ):
        assert (out / name).stat().st_size > 0, name
    with open(out / "scenarios.csv") as f:
        assert len(list(csv.DictReader(f))) == len(figures["scenarios"])
    summary = (out / "summary.md").read_text()
    assert "616" in summary and "Scenario 4" in summary


def test_phase2_report_folder_and_json(study_dir, tmp_path, capsys):
    out = tmp_path / "p2"
    assert (
        _run(
            [
                "experiment",
                "phase2",
                "--sessions",
                str(study_dir),
                "--out",
                str(out),
                "--seed",
                "3",
                "--batches",
                "2",
                "--json",
            ]
        )
        == 0
    )
    rows = json.loads(capsys.readouterr().out)
    assert {(r["train_window"], r["test_window"]) for r in rows} == {
        (w, t) for w in range(2, 7) for t in range(2, 6)
    }
    assert {r["filtered"] for r in rows} == {False, True}
    for tw in range(2, 6):
        assert (out / f"fig14-17_test_window_{tw}.png").exists()
    assert "Table III" in (out / "summary.md").read_text()
    assert (
        _run(
            [
                "experiment",
                "phase2",
                "--sessions",
                str(study_dir),
                "--out",
                str(out),
                "--batches",
                "1",
            ]
        )
        == 0
    )
    assert "report:" in capsys.readouterr().out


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
