"""``grasp-assistant parse``: human and JSON output, exit codes, a user's taught phrases."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from assistant.cli import main
from assistant.language.parser import CommandParser
from assistant.language.phrasebook import PhraseBook


def test_json_one_object_per_line(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["parse", "--json", "move down and left a little", "stop", "make me a sandwich"])
    assert code == 0
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [line["kind"] for line in lines] == ["command", "meta", "rejected"]
    assert [c["primitive"] for c in lines[0]["commands"]] == ["D", "L"]
    assert lines[0]["commands"][0] == {
        "primitive": "D",
        "magnitude": "very_small",
        "factor": 0.1,
        "distance_m": None,
        "angle_deg": None,
    }
    assert lines[1]["meta"] == "stop"
    assert len(lines[2]["suggestions"]) == 3 and lines[2]["reason"] == "no_match"
    for line in lines:
        assert {"text", "kind", "commands", "meta", "confidence", "suggestions"} <= set(line)


def test_human_output(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["parse", "mvoe dwn a littel", "go"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("'mvoe dwn a littel' → move down a little")
    assert "rejected (no_direction)" in out[1] and "'move left'" in out[1]


def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        main(["parse"])
    assert e.value.code == 2
    with pytest.raises(SystemExit) as e:
        main(["parse", "--user", "!!", "left"])
    assert e.value.code == 2
    assert "argument --user: a user name needs letters or digits" in capsys.readouterr().err


def test_user_phrases_apply(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    book = PhraseBook.load("ada", tmp_path)
    assert book.teach("scoot", "move left", CommandParser(phrasebook=book)).accepted
    args = ["parse", "--json", "--users-dir", str(tmp_path)]
    assert main([*args, "--user", "ada", "scoot"]) == 0
    assert main([*args, "scoot"]) == 0
    with_user, without = (json.loads(x) for x in capsys.readouterr().out.splitlines())
    assert with_user["commands"][0]["primitive"] == "L"
    assert without["kind"] == "rejected"
