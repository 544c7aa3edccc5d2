"""``grasp-assistant learn evaluate`` and ``learn fit`` on real files."""

from __future__ import annotations

import argparse
import json

import pytest

from assistant.errors import AssistantError
from assistant.learning import cli
from assistant.learning.intent import IntentEngine
from assistant.learning.pose_stages import CommandStep, PoseStageClassifier

KEYS = {
    "predictor",
    "threshold",
    "tokens",
    "predictions",
    "correct",
    "net",
    "top1",
    "top3",
    "us_per_token",
}


def _run(argv: list[str]) -> int:
    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    args = parser.parse_args(argv)
    return args.func(args)


def test_evaluate_json_on_any_tokens(tmp_path, capsys):
    path = tmp_path / "words.txt"
    path.write_text("# a comment\nthe cat sat on the mat\n\nthe cat sat on the hat\nthe cat sat\n")
    assert _run(["learn", "evaluate", "--json", "--sequences", str(path)]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r["predictor"] for r in rows] == ["paper"] * 6 + ["frequency", "ipam", "backoff"]
    assert [r["threshold"] for r in rows] == [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, None, None, None]
    for row in rows:
        assert set(row) == KEYS
        assert row["tokens"] == 15
        assert row["net"] == 2 * row["correct"] - row["predictions"]
    # by hand: sequence 2 repeats "the cat sat on the" -> the paper's C finds "the cat" etc.
    assert rows[0]["correct"] > 0
    # --per-line: every line learned alone; nothing of line 1 helps line 2
    assert _run(["learn", "evaluate", "--json", "--per-line", "--sequences", str(path)]) == 0
    alone = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [set(r) for r in alone] == [KEYS] * 9
    assert alone[0]["correct"] == 0 and alone[0]["tokens"] == 15
    assert alone[-1]["top1"] < rows[-1]["top1"]


def test_evaluate_help_says_which_is_the_default(capsys):
    with pytest.raises(SystemExit):
        _run(["learn", "evaluate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--per-line" in text and "default: one table carried across all lines" in text


def test_evaluate_table_and_bad_input(tmp_path, capsys):
    path = tmp_path / "seq.txt"
    path.write_text("D D F D D F\nD D F\n")
    assert _run(["learn", "evaluate", "--sequences", str(path)]) == 0
    out = capsys.readouterr().out
    assert "paper" in out and "backoff" in out and "us/token" in out
    with pytest.raises(AssistantError, match="no such file"):
        _run(["learn", "evaluate", "--sequences", str(tmp_path / "missing.txt")])
    empty = tmp_path / "empty.txt"
    empty.write_text("\n# nothing\n")
    with pytest.raises(AssistantError, match="holds no sequence"):
        _run(["learn", "evaluate", "--sequences", str(empty)])
    binary = tmp_path / "bin.txt"
    binary.write_bytes(b"\xff\xfe\x00 D")
    with pytest.raises(AssistantError, match="UTF-8"):
        _run(["learn", "evaluate", "--sequences", str(binary)])


def test_fit_writes_models_the_engine_loads(session_dir, tmp_path, capsys):
    out = tmp_path / "models"
    assert _run(["learn", "fit", "--sessions", str(session_dir), "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["sessions"] == 12 and summary["patterns"] > 0
    assert (out / "patterns.json").exists() and (out / "stages.json").exists()
    # beside them, the classifier that knows the arm (issue 30, item 4); these logs have no pose
    assert summary["pose_stages_file"] == str(out / "pose_stages.json")
    pose = PoseStageClassifier.load(out / "pose_stages.json")
    assert pose.train_window == 3 and pose.classes_ == summary["stages"]
    assert pose.classify_recent([CommandStep("F"), CommandStep("D")]) is not None
    engine = IntentEngine.load(out)
    intent = engine.observe("F")
    assert intent.stage is None
    with pytest.raises(AssistantError, match="no such folder"):
        _run(["learn", "fit", "--sessions", str(tmp_path / "nowhere"), "--out", str(out)])
    (tmp_path / "blank").mkdir()
    with pytest.raises(AssistantError, match="no session logs"):
        _run(["learn", "fit", "--sessions", str(tmp_path / "blank"), "--out", str(out)])
