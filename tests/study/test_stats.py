"""``corpus stats`` on hand-made sessions with hand-counted figures, and the CLI around it."""

from __future__ import annotations

import json

import pytest

from assistant.cli import main
from assistant.sessions import SessionWriter
from assistant.study.stats import corpus_stats

SESSIONS = [
    # user, group, object, [(primitive, stage, ok)], grasped
    ("u01", "beginner", "spoon", [("L", "T", True), ("L", "T", True), ("D", "T", False),
                                  ("C", "G", True)], True),
    ("u01", "beginner", "key", [("L", "T", True), ("D", "T", True), ("C", "G", True)], True),
    ("u02", "advanced", "spoon", [("RR", "R", True), ("U", "M", True)], False),
]  # fmt: skip


def _write(folder, user, group, obj, commands, grasped):
    clock = iter(range(100))
    with SessionWriter(folder / f"{user}-{obj}.jsonl", clock=lambda: float(next(clock))) as w:
        w.write("session_start", session_id=f"{user}-{obj}", user=user, group=group, object=obj,
                learner_mode="off", simulated=True, seed=1, started_at=None)  # fmt: skip
        for i, (primitive, stage, ok) in enumerate(commands):
            w.write("utterance", source="simulated", text=primitive, parse={})
            w.write("command", index=i, primitive=primitive, magnitude="default", factor=0.3,
                    ok=ok, reason=None if ok else "table_collision", stage=stage)  # fmt: skip
        if grasped:
            w.write("grasp", success=True, object=obj)
        w.write("session_end", reason="grasped" if grasped else "gave_up",
                commands=len(commands), grasped=grasped)  # fmt: skip


@pytest.fixture()
def folder(tmp_path):
    for spec in SESSIONS:
        _write(tmp_path, *spec)
    return tmp_path


def test_figures_match_a_hand_count(folder):
    stats = corpus_stats(folder)
    assert stats.sessions == 3
    assert stats.commands == 9
    assert stats.refused == 1
    assert stats.grasped == 2 and stats.gave_up == 1
    assert stats.users == 2
    # Sequences: L L D C / L D C / RR U. Recurring (>= 2 occurrences): L D, D C, L D C.
    assert stats.patterns == 3
    assert stats.patterns_by_length[2] == 2
    assert stats.patterns_by_length[3] == 1
    assert stats.patterns_by_length[4] == 0
    assert stats.mean_commands_per_group == {
        "beginner": 3.5,
        "intermediate": None,
        "advanced": 2.0,
    }
    assert stats.mean_commands_per_object == {"spoon": 3.0, "key": 3.0}
    assert stats.stage_share == {"R": round(1 / 9, 4), "T": round(5 / 9, 4), "G": round(2 / 9, 4),
                                 "M": round(1 / 9, 4)}  # fmt: skip
    assert stats.simulated is True


def test_stats_json_has_the_documented_keys(folder, capsys):
    assert main(["corpus", "stats", "--json", str(folder)]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("sessions", "commands", "patterns", "grasped", "mean_commands_per_group",
                "stage_share"):  # fmt: skip
        assert key in out
    assert set(out["mean_commands_per_group"]) == {"beginner", "intermediate", "advanced"}
    assert set(out["stage_share"]) == {"R", "T", "G", "M"}
    assert out["sessions"] == 3 and out["patterns"] == 3


def test_stats_table_sets_the_papers_figures_beside_ours(folder, capsys):
    assert main(["corpus", "stats", str(folder)]) == 0
    out = capsys.readouterr().out
    assert "1052" in out and "616" in out
    assert "recurring patterns" in out


def test_a_missing_folder_is_one_clear_line(tmp_path, capsys):
    assert main(["corpus", "stats", str(tmp_path / "nope")]) == 1
    err = capsys.readouterr().err
    assert "is not a folder of session logs" in err
    assert "Traceback" not in err
    assert main(["corpus", "stats", str(tmp_path)]) == 1
    assert "holds no session logs" in capsys.readouterr().err


def test_generate_refuses_unknown_objects_and_an_existing_corpus(folder, tmp_path, capsys):
    assert main(["corpus", "generate", "--out", str(tmp_path), "--objects", "fork"]) == 2
    assert "unknown objects" in capsys.readouterr().err
    (folder / "manifest.json").write_text("{}")
    assert main(["corpus", "generate", "--out", str(folder), "--users", "u01"]) == 1
    assert "already holds a corpus" in capsys.readouterr().err


def test_corpus_without_an_action_prints_help(capsys):
    assert main(["corpus"]) == 2
    assert "generate" in capsys.readouterr().out
