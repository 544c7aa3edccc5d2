"""The assistant learns the person (issue 30): an object grasped before is taken most of the way.

A person who follows the line mode's ``next:`` hints grasped the spoon in 9, 9 and 9 commands
and the key in 15, 9 and 9 with the paper's settings: their own grasps did not change what the
learner did. With the default (``personal``) settings the gripper is taken, after their first
command, to where and as they grasped the object before.
"""

from __future__ import annotations

import json

import pytest

from assistant.app import build_assistant
from assistant.config import Config
from assistant.dialogue.hints import render_guidance
from assistant.robot.guidance import grasp_guidance
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.types import ActionResult
from assistant.robot.views import ObjectView, others_on_table, scene_boxes

FOLLOW_UP = {"around": "close the gripper", "table_close": "close the gripper",
             "gripping": "move up"}  # fmt: skip
"""The hints that end in an instruction rather than a quoted phrase (``test_guidance``)."""


@pytest.fixture(scope="module")
def arm():
    with PyBulletArm() as a:
        yield a


def _session(arm, tmp_path, name: str, **options):
    return build_assistant(
        Config.of(
            object_name=name,
            user="ana",
            learner="offline",
            sessions_dir=tmp_path / "sessions",
            users_dir=tmp_path / "users",
            **options,
        ),
        robot=arm,
    )


def _hint(assistant, name: str) -> str:
    """What the hints tell the person to say now: the first phrase quoted, or the advice."""
    robot = assistant.robot
    obj = ObjectView.of(robot, name, scene_boxes(name))
    hints = grasp_guidance(robot.state(), obj, others_on_table(robot, name))
    quoted = [
        t.split("'")[1] for t in (render_guidance(h.key, h.params) for h in hints) if "'" in t
    ]
    return quoted[0] if quoted else FOLLOW_UP[hints[-1].key]


def _grasp_by_the_hints(assistant, name: str, limit: int = 20) -> list[str]:
    said: list[str] = []
    while not assistant.done:
        assert len(said) < limit, said
        said.append(_hint(assistant, name))
        assistant.handle_text(said[-1])
    assert assistant.grasped, said
    return said


def _events(assistant) -> list[dict]:
    return [json.loads(line) for line in assistant.writer.path.read_text().splitlines()]


@pytest.mark.parametrize("name", ["spoon", "key"])
def test_by_the_third_grasp_a_person_who_follows_the_hints_says_little(arm, tmp_path, name):
    counts, moves = [], []
    for _ in range(3):
        assistant = _session(arm, tmp_path, name)
        counts.append(len(_grasp_by_the_hints(assistant, name)))
        moves.append([e for e in _events(assistant) if e["type"] == "autonomous_move"])
    assert counts[2] <= 5 and counts[2] <= 0.55 * counts[0], counts
    for later in moves[1:]:  # taken there after the first command, announced, made
        (habit,) = [m for m in later if m["reason"] == "habit"]
        assert habit["announced"] and habit["accepted"] and habit["ok"]


def test_the_early_move_is_said_before_it_starts_and_undone_on_undo(arm, tmp_path):
    _grasp_by_the_hints(_session(arm, tmp_path, "spoon"), "spoon")
    assistant = _session(arm, tmp_path, "spoon")
    assert any(n.key == "orientation_predicted" and "after your first command" in n.text
               for n in assistant.notices)  # fmt: skip
    reply = assistant.handle_text("tilt down")
    keys = [m.key for m in reply.messages]
    assert keys.index("announce_autonomous") < len(keys)
    (said,) = [m.text for m in reply.messages if m.key == "announce_autonomous"]
    assert said.startswith("Heads up: you grasped the spoon this way before")
    first, moved = reply.results[0].after, arm.state()
    assert moved.tool_xyz[2] < first.tool_xyz[2] - 0.05  # down around the spoon
    assistant.handle_text("undo")
    assert arm.state().tool_xyz == pytest.approx(first.tool_xyz, abs=2e-3)
    assistant.finish()


def test_the_early_move_is_not_made_when_the_arm_would_refuse_it(arm, tmp_path, monkeypatch):
    _grasp_by_the_hints(_session(arm, tmp_path, "key"), "key")
    assistant = _session(arm, tmp_path, "key")
    check = arm.check

    def refuse_moves_to(action, **kwargs):
        if action.kind == "move_to":
            state = arm.state()
            return ActionResult(False, state, state, reason="object_collision")
        return check(action, **kwargs)

    monkeypatch.setattr(arm, "check", refuse_moves_to)
    reply = assistant.handle_text("tilt down")
    assert "announce_autonomous" not in [m.key for m in reply.messages]
    assert len(reply.results) == 1  # only the person's own command moved the arm
    assistant.finish()
    (refused,) = [e for e in _events(assistant) if e["type"] == "autonomous_move"]
    assert refused["reason"] == "habit" and not refused["announced"]
    assert refused["refusal"] == "object_collision"
