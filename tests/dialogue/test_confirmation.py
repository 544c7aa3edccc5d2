"""Issue 15: a middling confidence asks "Did you say ...?", and the answer decides, through the
real parser, PyBullet arm and session log."""

from __future__ import annotations

import pytest

from assistant.app import build_assistant
from assistant.config import Config
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.sessions import load_session


@pytest.fixture(scope="module")
def arm():
    with PyBulletArm() as a:
        yield a


@pytest.fixture
def session(arm, tmp_path):
    assistant = build_assistant(
        Config.of(
            object_name="spoon",
            user="ana",
            learner="off",
            session_path=tmp_path / "s.jsonl",
            users_dir=tmp_path / "u",
        ),
        robot=arm,
    )
    yield assistant
    assistant.finish()


def _heard(session, text: str, *, ask: bool = False):
    return session.handle_parse(session.parser.parse(text), source="microphone", ask=ask)


def test_a_middling_command_is_asked_about_and_yes_carries_it_out(session, arm):
    before = arm.state().tool_xyz
    reply = _heard(session, "move left", ask=True)
    assert reply.results == () and "Did you say 'move left'?" in " ".join(reply.lines)
    assert arm.state().tool_xyz == before
    reply = _heard(session, "yes")
    assert [r.ok for r in reply.results] == [True]
    assert arm.state().tool_xyz[1] > before[1] + 0.01  # moved left (+y)
    events = [e for e in load_session(session.writer.path).events if e["type"] == "confirmation"]
    assert [e["confirmed"] for e in events] == [None, True]


def test_no_moves_nothing_and_asks_again(session, arm):
    before = arm.state().tool_xyz
    _heard(session, "move down a lot", ask=True)
    reply = _heard(session, "no")
    assert reply.results == () and "Say it again" in " ".join(reply.lines)
    assert arm.state().tool_xyz == before


def test_another_command_instead_of_an_answer_drops_the_question(session, arm):
    _heard(session, "open the gripper", ask=True)
    reply = _heard(session, "move up a little")
    assert len(reply.results) == 1 and reply.results[0].ok
    assert "nothing to say yes or no to" in " ".join(_heard(session, "yes").lines)


def test_a_stop_is_never_asked_about(session):
    reply = _heard(session, "stop", ask=True)
    assert "Did you say" not in " ".join(reply.lines)
