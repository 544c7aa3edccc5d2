"""The session time model: every part added up from a log, measured time for a person's log."""

from __future__ import annotations

from pathlib import Path

import pytest

from assistant.sessions.store import Session
from assistant.speech.endpoint import EndpointerConfig
from assistant.study import timing
from assistant.study.assumptions import CONSERVATIVE, DEFAULT


def _session(simulated: bool, group: str = "beginner") -> Session:
    events = [
        {"type": "session_start", "t": 0.0, "user": "u", "group": group, "object": "spoon",
         "simulated": simulated},
        {"type": "utterance", "t": 0.0, "text": "move down a little"},
        {"type": "command", "t": 1.5, "primitive": "D"},
        {"type": "autonomous_move", "t": 1.5, "reason": "orientation",
         "pose_before": {"sim_time_s": 1.5}, "pose_after": {"sim_time_s": 1.75}},
        {"type": "autonomous_move", "t": 2.0, "reason": "approach_stage",
         "target_xyz": [0.3, 0.0, 0.03], "accepted": True, "announced": True,
         "pose_before": {"sim_time_s": 1.75}, "pose_after": {"sim_time_s": 2.0}},
        {"type": "utterance", "t": 2.0, "text": "close"},
        {"type": "command", "t": 3.0, "primitive": "C"},
        {"type": "session_end", "t": 3.25},
    ]  # fmt: skip
    return Session(path=Path("x.jsonl"), events=events)


def test_a_simulated_session_is_thinking_speaking_recognition_announcement_and_motion():
    t = timing.session_time(_session(True))
    said = timing.announcement(turns=True)
    assert "turning the gripper" in said
    assert t.think_s == pytest.approx(2 * 1.35)
    assert t.speak_s == pytest.approx(5 / 2.5)
    assert t.recognize_s == pytest.approx(2 * (0.5 + 0.0019))
    # Shown: read while the arm turns and moves (0.5 s of it); only the rest adds time.
    assert t.announce_s == pytest.approx(len(said.split()) / (238 / 60) - 0.5)
    assert t.motion_s == pytest.approx(3.25)
    assert t.total_s == pytest.approx(t.think_s + t.speak_s + t.recognize_s + t.announce_s + 3.25)
    assert not t.measured and t.utterances == 2
    spoken = timing.session_time(_session(True), announce="spoken")
    assert spoken.announce_s == pytest.approx(len(said.split()) / 2.5)
    with pytest.raises(ValueError, match="announce"):
        timing.session_time(_session(True), announce="sung")


def test_a_persons_session_is_measured_by_its_own_clock():
    t = timing.session_time(_session(False))
    assert t.measured and t.total_s == pytest.approx(3.25) and t.think_s == 0.0


def test_the_constants_follow_the_code_they_cite():
    assert EndpointerConfig().end_silence_ms / 1000 == timing.ENDPOINT_SILENCE_S
    assert DEFAULT.think_s == 1.35  # KLM's M, the same for every group
    assert pytest.approx(150 / 60) == timing.SPEAKING_RATE_WPS == DEFAULT.speaking_wps


def test_the_conservative_model_charges_more_per_move_and_less_per_command():
    plain = timing.session_time(_session(True))
    low = timing.session_time(_session(True), assumptions=CONSERVATIVE)
    assert low.think_s == pytest.approx(2 * 0.9) and low.speak_s == pytest.approx(5 / 3.0)
    said = timing.announcement(turns=True)
    # Said before the move at the faster rate, then a look: 2 s for the one approach.
    assert low.announce_s == pytest.approx(len(said.split()) / 3.0 + 2.0)
    assert low.announce_s > plain.announce_s


def test_the_early_move_is_timed_by_the_sentence_it_says():
    """An approach to where the person grasped the object before (``habit``) says so."""
    session = _session(True)
    session.events[0]["orientation"] = {"grasps": 2, "source": "own"}
    session.events[4]["reason"] = "habit"
    said = timing.announcement(turns=True, object_name="spoon", habit_grasps=2)
    assert said.startswith("Heads up: you grasped the spoon this way twice before")
    spoken = timing.session_time(session, announce="spoken")
    assert spoken.announce_s == pytest.approx(len(said.split()) / 2.5)


def test_a_move_to_the_learned_height_is_announced_as_going_down_around_the_object():
    """Issue 18: the time model charges the sentence the assistant says, naming the object."""
    start = {"orientation": {"height_m": 0.001}, "object_xyz": [0.3, 0.0, 0.004]}
    learned = {"target_xyz": [0.3, 0.0, 0.005]}
    fallback = {"target_xyz": [0.3, 0.0, 0.027]}  # the paper's 2.3 cm: the learned was refused
    assert timing.went_around(start, learned) and not timing.went_around(start, fallback)
    assert not timing.went_around({"object_xyz": [0.3, 0.0, 0.004]}, learned)  # no learned height
    around = timing.announcement(around=True, object_name="spoon")
    assert around == "Heads up: I'm moving on my own down around the spoon. Say 'stop'."
    assert "just above the spoon" in timing.announcement(object_name="spoon")
