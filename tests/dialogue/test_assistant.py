"""The runner with the real parts: parser, PyBullet arm, session log — as a typed session runs."""

from __future__ import annotations

import threading
import time

import pytest

from assistant.app import build_assistant
from assistant.config import Config
from assistant.dialogue.assistant import Assistant
from assistant.dialogue.types import DialogueConfig
from assistant.language.parser import CommandParser
from assistant.learning.types import Intent
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.sessions import load_session
from tests.fakes import FakeRobot, ScriptedIntent

SPOON_BY_TYPING = [
    "tilt down",
    "tilt down a little",
    "tilt down a little",
    "rotate left more",
    "move left a lot",
    "move forward",
    "move right a little",
    "move forward a little",
    "move right a little",
    "move down a lot",
    "move down a lot",
    "move down",
    "close the gripper",
    "move up",
]
"""What a user types, from the home pose, to grasp the spoon (the README's walk-through)."""


@pytest.fixture(scope="module")
def arm():
    with PyBulletArm() as a:
        yield a


@pytest.mark.parametrize("motion", ["toward", "paper"])
def test_typing_grasps_the_spoon_and_logs_every_event(arm, tmp_path, motion):
    path = tmp_path / "s.jsonl"
    assistant = build_assistant(
        Config.of(
            object_name="spoon",
            user="ana",
            session_path=path,
            users_dir=tmp_path / "users",
            motion=motion,
        ),
        robot=arm,
    )
    replies = [assistant.handle_text(line) for line in SPOON_BY_TYPING]
    assert all(r.parse.kind == "command" for r in replies)
    assert all(result.ok for r in replies for result in r.results)
    assert replies[-1].grasped and assistant.done
    assert arm.grasp_status().success
    session = load_session(path)
    assert session.grasped and not session.truncated
    assert session.primitives == [
        "TD",
        "TD",
        "TD",
        "RL",
        "L",
        "F",
        "R",
        "F",
        "R",
        "D",
        "D",
        "D",
        "C",
        "U",
    ]
    types = [e["type"] for e in session.events]
    assert types[0] == "session_start" and types[-2:] == ["grasp", "session_end"]
    assert types.count("utterance") == len(SPOON_BY_TYPING)
    first = session.commands[0]
    assert first["pose_before"]["pitch_deg"] == pytest.approx(-45, abs=0.1)
    assert first["pose_after"]["pitch_deg"] == pytest.approx(-72, abs=0.5)


def test_nonsense_never_moves_the_arm(arm, tmp_path):
    assistant = build_assistant(
        Config.of(object_name="key", user="ana", record=False, users_dir=tmp_path / "users"),
        robot=arm,
    )
    before = arm.state()
    for text in ["make me a sandwich", "", "!!!!", "x" * 10_000, b"\xff\xfe move", "go"]:
        reply = assistant.handle_text(text)
        assert reply.parse.kind == "rejected" and reply.results == ()
        assert reply.lines  # the user is told something
    assert arm.state().joints_deg == pytest.approx(before.joints_deg, abs=1e-3)


def test_a_refused_move_says_why_and_moves_nothing(arm, tmp_path):
    assistant = build_assistant(
        Config.of(object_name="spoon", user="ana", record=False, users_dir=tmp_path / "users"),
        robot=arm,
    )
    before = arm.state()
    reply = assistant.handle_text("move down forty centimetres")
    assert reply.results and not reply.results[0].ok
    assert reply.results[0].reason in {"table_collision", "out_of_reach", "joint_limit"}
    assert "can't" in " ".join(reply.lines)
    assert arm.state().tool_xyz == pytest.approx(before.tool_xyz, abs=1e-4)


def test_stop_from_another_thread_halts_a_move_midway(tmp_path):
    with PyBulletArm(realtime=True) as arm:
        assistant = build_assistant(
            Config.of(object_name="spoon", user="ana", record=False, users_dir=tmp_path / "users"),
            robot=arm,
        )
        start = arm.state().tool_xyz
        threading.Timer(0.15, assistant.stop_now).start()
        t0 = time.perf_counter()
        reply = assistant.handle_text("move left a lot")
        elapsed = time.perf_counter() - t0
    (result,) = reply.results
    assert not result.ok and result.reason == "stopped"
    moved = abs(result.after.tool_xyz[1] - start[1])
    planned = 0.9 * 0.17  # "a lot" of the spoon's 17 cm to the left
    assert 0.0 < moved < planned / 2
    assert elapsed < 1.0  # a move of ~1.4 s real time was cut short
    assert any("Stopped" in line for line in reply.lines)


def test_teaching_a_phrase_persists_for_the_user(arm, tmp_path):
    users = tmp_path / "users"
    a = build_assistant(
        Config.of(object_name="spoon", user="Ana", record=False, users_dir=users), robot=arm
    )
    assert a.handle_text("when I say scoot, I mean move left").lines[-1].startswith("Got it")
    b = build_assistant(
        Config.of(object_name="spoon", user="Ana", record=False, users_dir=users), robot=arm
    )
    reply = b.handle_text("scoot a little")
    assert [c.primitive for c in reply.parse.commands] == ["L"]
    assert reply.results[0].ok
    other = build_assistant(
        Config.of(object_name="spoon", user="Bo", record=False, users_dir=users), robot=arm
    )
    assert other.handle_text("scoot").parse.kind == "rejected"


def test_a_taught_phrase_can_be_forgotten_and_is_gone_for_good(arm, tmp_path):
    users = tmp_path / "users"
    a = build_assistant(
        Config.of(object_name="spoon", user="Ana", record=False, users_dir=users), robot=arm
    )
    a.handle_text("when I say scoot, I mean move left")
    a.handle_text("when I say zorp, I mean close the gripper")
    assert a.handle_text("forget scoot").lines[-1] == "Forgotten: 'scoot' means nothing to me now."
    assert a.handle_text("scoot").parse.kind == "rejected"
    assert a.handle_text("forget scoot").lines[-1] == (
        "You haven't taught me 'scoot'. Your words are 'zorp'."
    )
    b = build_assistant(
        Config.of(object_name="spoon", user="Ana", record=False, users_dir=users), robot=arm
    )
    assert b.handle_text("scoot").parse.kind == "rejected"
    assert b.handle_text("zorp").parse.commands[0].primitive == "C"


def test_an_autonomous_move_is_announced_before_the_arm_moves():
    robot = FakeRobot()
    seen: list[tuple[str, int]] = []
    intent = ScriptedIntent(
        [
            Intent(
                next_command="D",
                next_probability=0.8,
                stage="T",
                stage_probability=0.9,
                approach=True,
            )
        ]
    )
    assistant = Assistant(
        robot=robot, parser=CommandParser(), config=DialogueConfig("spoon"), intent=intent
    )
    assistant.on_message = lambda m: seen.append((m.key, len(robot.actions)))
    reply = assistant.handle_text("move down")
    assert intent.observed == ["D"]
    assert [a.kind for a in robot.actions] == ["translate", "move_to"]
    announce = dict(seen)["announce_autonomous"]
    assert announce == 1  # announced after the user's move, before the autonomous one
    assert robot.actions[1].target_xyz == pytest.approx((0.35, 0.0, 0.028))
    assert reply.results[1].ok
