"""Issue 18: the autonomous move with orientation ends as high as earlier grasps closed, the
fingers around the object, checked whole on the real arm; refused, it ends at the paper's 2.3 cm."""

from __future__ import annotations

import pytest

from assistant.dialogue.approach import approach_action
from assistant.dialogue.assistant import Assistant
from assistant.dialogue.types import DialogueConfig
from assistant.language.parser import CommandParser
from assistant.learning.orientation import GraspPose, OrientationPredictor
from assistant.learning.types import Intent
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.types import ActionResult, RobotAction
from tests.fakes import FakeRobot, ScriptedIntent

CLIP = (0.34, -0.10, 0.003)
"""The clip's geometric centre on the table (``sim/scene.toml``): 6 mm tall."""


def _approach(**hint: object) -> Intent:
    return Intent(stage="T", stage_probability=0.9, approach=True, **hint)  # type: ignore[arg-type]


def _history_of_closes(*heights: float) -> list[GraspPose]:
    return [GraspPose(f"u{i}", "clip", -90.0, 0.0, (0.0, 0.0), h) for i, h in enumerate(heights)]


def test_the_height_comes_from_where_earlier_grasps_closed():
    """A hand-made history: closes 1 mm below to 1 mm above the centre; the move ends above
    where most of them closed (mean + one SD), not the paper's 2.3 cm."""
    history = _history_of_closes(-0.001, 0.0, 0.001)
    prediction = OrientationPredictor().fit(history).predict("me", "clip")
    assert prediction is not None and prediction.height_m == pytest.approx(0.0008)
    move = approach_action(DialogueConfig("clip"), CLIP, _approach(height_m=prediction.height_m))
    assert move.target_xyz == pytest.approx((0.34, -0.10, 0.0038))
    # The learner without orientation (study 2, ``auto``) keeps the paper's 2.3 cm.
    assert approach_action(DialogueConfig("clip"), CLIP, _approach()).target_xyz[2] == 0.026
    # As does a runner that found the learned move refused.
    paper = approach_action(
        DialogueConfig("clip"), CLIP, _approach(height_m=0.0), learned_height=False
    )
    assert paper.target_xyz[2] == 0.026


def test_the_real_arm_lets_open_fingers_end_around_the_object_but_not_on_it():
    with PyBulletArm() as arm:
        arm.reset(object_name="clip")
        assert arm.execute(RobotAction("rotate", joint="pitch", delta_deg=-45.0)).ok
        centre = arm.object_position()
        around = arm.check(RobotAction("move_to", target_xyz=centre, pitch_deg=-90.0))
        assert around.ok, around.detail  # the open fingers either side of the 4 cm clip
        assert arm.execute(RobotAction("close")).ok
        on = arm.check(RobotAction("move_to", target_xyz=centre, pitch_deg=-90.0))
        assert (on.ok, on.reason) == (False, "object_collision") and "clip" in on.detail
        assert arm.state().tool_xyz[2] > 0.05  # checked, not moved
        # Closed fingers 1.5 mm above the clip's 6 mm top: clear by more than the 1 mm margin.
        above = (*centre[:2], 0.0075)
        assert arm.check(RobotAction("move_to", target_xyz=above, pitch_deg=-90.0)).ok
        # A person's own move may touch the object (that is how a grasp is made).
        assert arm.check(RobotAction("translate", delta_xyz=(0.0, 0.0, -0.01))).ok


class _RefusesLow(FakeRobot):
    """Refuses any approach ending lower than 2 cm (as the arm would one touching the object)."""

    def check(self, action: RobotAction, *, after: tuple[RobotAction, ...] = ()) -> ActionResult:
        if action.kind == "move_to" and action.target_xyz and action.target_xyz[2] < 0.02:
            return ActionResult(False, self._state, self._state, reason="object_collision")
        return super().check(action, after=after)


def test_a_refused_learned_endpoint_falls_back_to_the_papers_height():
    robot = _RefusesLow(object_xyz=CLIP, object_name="clip")
    intent = ScriptedIntent([_approach(height_m=0.0)])
    assistant = Assistant(
        robot=robot, parser=CommandParser(), config=DialogueConfig("clip"), intent=intent
    )
    reply = assistant.handle_text("move down")
    moves = [a for a in robot.actions if a.kind == "move_to"]
    assert [m.target_xyz for m in moves] == [pytest.approx((0.34, -0.10, 0.026))]
    said = next(m.text for m in reply.messages if m.key == "announce_autonomous")
    assert "just above the clip" in said  # not "around": the move stops above it


def test_a_move_to_the_learned_height_says_it_goes_down_around_the_object():
    robot = FakeRobot(object_xyz=CLIP, object_name="clip")
    assistant = Assistant(
        robot=robot,
        parser=CommandParser(),
        config=DialogueConfig("clip"),
        intent=ScriptedIntent([_approach(height_m=0.0)]),
    )
    reply = assistant.handle_text("move down")
    assert [a.target_xyz for a in robot.actions if a.kind == "move_to"] == [(0.34, -0.10, 0.003)]
    said = next(m.text for m in reply.messages if m.key == "announce_autonomous")
    assert "down around the clip" in said and "(" not in said  # the object, no coordinates
    done = [m.text for m in reply.messages if m.key == "moved" and m.params.get("autonomous")]
    assert done and "around the clip" in done[-1] and "'move down'" not in done[-1]


def test_no_move_when_the_papers_endpoint_is_refused_too():
    robot = FakeRobot(object_xyz=CLIP, object_name="clip")
    robot.refuse["move_to"] = "joint_limit"
    assistant = Assistant(
        robot=robot,
        parser=CommandParser(),
        config=DialogueConfig("clip"),
        intent=ScriptedIntent([_approach(height_m=0.0)]),
    )
    assistant.handle_text("move down")
    assert [a.kind for a in robot.actions] == ["translate"]


def test_a_persons_autonomous_move_never_knocks_the_object(tmp_path):
    """Tried as a person (`run --learner offline --learner-settings unfiltered`, the spoon):
    the approach was checked from before the wrist's turn, so the turned fingers came down on
    the handle and pushed the spoon 4 cm away; checked after the turn, the slanting line to the
    learned height swept the fingers through the spoon, so the paper's 2.3 cm was taken. Coming
    straight down from 2.3 cm above the learned point, the open fingers end around the spoon,
    which stays where it was, and a close holds it."""
    from assistant.app import build_assistant
    from assistant.config import Config

    a = build_assistant(
        Config.of(
            object_name="spoon",
            user="pat",
            learner="offline",
            learner_settings="unfiltered",
            sessions_dir=tmp_path / "s",
            users_dir=tmp_path / "u",
        )
    )
    try:
        where = a.robot.object_position()
        moved = []
        for line in ("move left a lot", "move back a little", "move down a lot"):
            reply = a.handle_text(line)
            moved += [m.text for m in reply.messages if m.key == "announce_autonomous"]
        assert moved and "down around the spoon" in moved[0]
        assert a.robot.object_position() == pytest.approx(where, abs=1e-3)
        closed = a.handle_text("close the gripper")
        assert closed.results[0].extra["grasp"]["held"] is True
    finally:
        a.robot.close()


def test_a_move_offered_and_accepted_is_announced_as_the_move_it_makes():
    """Confirm mode: the offer and, after "yes", the announcement both say "down around the
    clip" (the announcement after "yes" had said "just above" for every move)."""
    robot = FakeRobot(object_xyz=CLIP, object_name="clip")
    assistant = Assistant(
        robot=robot,
        parser=CommandParser(),
        config=DialogueConfig("clip", confirm_autonomous=True),
        intent=ScriptedIntent([_approach(height_m=0.0)]),
    )
    offer = assistant.handle_text("move down")
    offered = next(m.text for m in offer.messages if m.key == "offer_autonomous")
    assert "Shall I move down around it?" in offered and "the clip" in offered
    reply = assistant.handle_text("yes")
    said = next(m.text for m in reply.messages if m.key == "announce_autonomous")
    assert said == "Heads up: I'm moving on my own down around the clip. Say 'stop'."
    assert [a.target_xyz for a in robot.actions if a.kind == "move_to"] == [(0.34, -0.10, 0.003)]


def test_undoing_the_move_around_the_object_goes_back_up_the_way_it_came(tmp_path):
    """The move down around the spoon came straight down from 2.3 cm above it; "undo" goes back
    up that line before turning the gripper back (turning it on the way up swung the fingers
    into the spoon: "Something blocked the arm")."""
    from assistant.app import build_assistant
    from assistant.config import Config

    a = build_assistant(
        Config.of(
            object_name="spoon",
            user="pat",
            learner="offline",
            learner_settings="unfiltered",
            sessions_dir=tmp_path / "s",
            users_dir=tmp_path / "u",
        )
    )
    try:
        for line in ("move left a lot", "move back a little"):
            a.handle_text(line)
        before = a.robot.state()
        where = a.robot.object_position()
        a.handle_text("move down a lot")
        undone = a.handle_text("undo")
        assert undone.results and undone.results[-1].ok
        assert "Undoing my own move" in " ".join(undone.lines)
        assert a.robot.object_position() == pytest.approx(where, abs=1e-3)
        assert a.robot.state().pitch_deg == pytest.approx(before.pitch_deg, abs=1.0)
    finally:
        a.robot.close()
