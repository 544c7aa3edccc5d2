"""Session logs: append-only JSONL, flushed per event, reloadable after a crash."""

from __future__ import annotations

import json

import pytest

from assistant.errors import SessionFormatError
from assistant.sessions import SessionWriter, load_session, load_sessions, new_session_id


class _Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def _write_session(path, n_commands=5):
    clock = _Clock()
    with SessionWriter(path, clock=clock) as w:
        w.write("session_start", session_id="s1", user="ana", group="beginner", object="spoon")
        for i in range(n_commands):
            clock.now += 1.5
            w.write("command", index=i, primitive=["D", "L", "C"][i % 3], stage="T", ok=True)
        w.write("session_end", reason="grasped", commands=n_commands, grasped=True)
    return path


def test_events_are_one_json_object_per_line_with_type_version_and_time(tmp_path):
    path = _write_session(tmp_path / "s.jsonl")
    lines = path.read_text(encoding="utf-8").splitlines()
    assert len(lines) == 7
    first, second = json.loads(lines[0]), json.loads(lines[1])
    assert list(first)[:3] == ["type", "v", "t"]
    assert first["type"] == "session_start" and first["v"] == 1 and first["t"] == 0.0
    assert second["t"] == 1.5 and second["primitive"] == "D"


def test_each_event_is_on_disk_as_soon_as_it_is_written(tmp_path):
    path = tmp_path / "live.jsonl"
    w = SessionWriter(path)
    w.write("session_start", user="ana", object="key")
    w.write("command", index=0, primitive="U", ok=True)
    # Not closed: a crash now must still leave both events readable.
    session = load_session(path)
    assert [e["type"] for e in session.events] == ["session_start", "command"]
    w.close()


def test_a_log_cut_mid_line_reloads_everything_before_the_cut(tmp_path):
    path = _write_session(tmp_path / "cut.jsonl")
    data = path.read_bytes()
    lines = data.split(b"\n")
    keep = b"\n".join(lines[:4]) + b"\n" + lines[4][: len(lines[4]) // 2]
    for cut in (keep, data[:-1][: data.rfind(b"\n", 0, len(data) - 1) + 5]):
        path.write_bytes(cut)
        session = load_session(path)
        assert session.truncated
        assert session.events[0]["type"] == "session_start"
        complete = cut.count(b"\n")
        assert len(session.events) == complete


def test_truncated_multibyte_character_is_tolerated(tmp_path):
    path = tmp_path / "utf.jsonl"
    with SessionWriter(path) as w:
        w.write("session_start", user="José", object="clip")
        w.write("utterance", text="más abajo")
    data = path.read_bytes()
    path.write_bytes(data[: data.index("á".encode()) + 1])  # cut inside "á"
    session = load_session(path)
    assert session.truncated and len(session.events) == 1 and session.user == "José"


def test_session_accessors(tmp_path):
    session = load_session(_write_session(tmp_path / "s.jsonl", n_commands=4))
    assert session.user == "ana" and session.group == "beginner" and session.object_name == "spoon"
    assert session.primitives == ["D", "L", "C", "D"]
    assert session.stages == ["T"] * 4
    assert session.grasped and not session.truncated


def test_a_file_that_is_not_a_session_is_refused_with_its_name(tmp_path):
    bad = tmp_path / "notes.jsonl"
    bad.write_text("hello\n")
    with pytest.raises(SessionFormatError, match=r"notes\.jsonl"):
        load_session(bad)
    empty = tmp_path / "empty.jsonl"
    empty.write_bytes(b"")
    with pytest.raises(SessionFormatError, match="not a session log"):
        load_session(empty)
    with pytest.raises(SessionFormatError, match="cannot read"):
        load_session(tmp_path / "missing.jsonl")


def test_a_garbled_middle_line_is_skipped_and_reported(tmp_path):
    path = _write_session(tmp_path / "g.jsonl")
    lines = path.read_text().splitlines()
    lines[2] = "{not json"
    path.write_text("\n".join(lines) + "\n")
    session = load_session(path)
    assert session.skipped_lines == [3] and not session.truncated
    assert len(session.events) == 6


def test_the_writer_never_overwrites_an_existing_log(tmp_path):
    path = _write_session(tmp_path / "s.jsonl")
    before = path.read_bytes()
    with pytest.raises(FileExistsError):
        SessionWriter(path)
    assert path.read_bytes() == before


def test_session_ids_do_not_collide_even_in_the_same_second():
    ids = {new_session_id("ana", "spoon", now=1_700_000_000) for _ in range(5000)}
    assert len(ids) == 5000
    assert all(i.startswith("20231114T221320Z-ana-spoon-") for i in ids)


def test_load_sessions_reads_folders_sorted(tmp_path):
    for name in ("b", "a", "c"):
        _write_session(tmp_path / "sub" / f"{name}.jsonl")
    sessions = load_sessions([tmp_path])
    assert [s.path.stem for s in sessions] == ["a", "b", "c"]


def test_non_finite_numbers_are_refused_rather_than_written_as_invalid_json(tmp_path):
    with SessionWriter(tmp_path / "n.jsonl") as w, pytest.raises(ValueError):
        w.write("command", factor=float("nan"))
