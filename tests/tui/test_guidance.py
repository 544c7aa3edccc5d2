"""Grasp guidance and the scene drawing, from the real geometry of the real arm."""

from __future__ import annotations

import pytest

from assistant.dialogue.hints import render_guidance
from assistant.language.parser import CommandParser
from assistant.robot.guidance import grasp_guidance, roll_error_deg
from assistant.robot.motion import plan
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.scene import load_scene
from assistant.robot.views import GripperView, ObjectView, others_on_table, urdf_boxes
from assistant.tui.picture import FINGER, JAW, LAYER_STYLES, OBJECT, top_and_front

OBJECTS = ("comb", "spoon", "tweezers", "key", "clip")


@pytest.fixture(scope="module")
def arm():
    with PyBulletArm(seed=0) as a:
        yield a


def view_of(arm: PyBulletArm, name: str) -> ObjectView:
    urdf = load_scene().object(name).urdf
    return ObjectView(name, arm.object_position(name), arm.object_yaw_deg(name), urdf_boxes(urdf))


def drive(arm: PyBulletArm, *lines: str) -> None:
    parser = CommandParser()
    for line in lines:
        for command in parser.parse(line).commands:
            result = arm.execute(plan(command, arm.state(), arm.object_position()))
            assert result.ok, (line, result.reason)


@pytest.mark.parametrize("name", OBJECTS)
def test_the_roll_needed_is_the_simulators(arm, name):
    arm.reset(object_name=name)
    obj = view_of(arm, name)
    error = roll_error_deg(GripperView.of(arm.state()), obj)
    assert error == pytest.approx(arm.grasp_yaw_error_deg(), abs=0.01)
    hints = {h.key: h.params for h in grasp_guidance(arm.state(), obj)}
    assert hints["tilt_down"]["pitch_deg"] == pytest.approx(-45, abs=0.1)
    assert hints["roll"]["direction"] == ("left" if error > 0 else "right")
    # From home the comb is under the fingertips; the others are off to a side.
    assert ("above" if name == "comb" else "beside") in hints


def test_the_readme_approach_is_above_then_around_then_gripping_then_holding(arm):
    arm.reset(object_name="spoon")
    drive(arm, "tilt down", "tilt down a little", "tilt down a little", "rotate left more")
    drive(arm, "move left a lot", "move forward", "move right a little", "move forward a little")
    drive(arm, "move right a little", "move down a lot")
    spoon = view_of(arm, "spoon")
    keys = [h.key for h in grasp_guidance(arm.state(), spoon)]
    assert keys == ["roll_ok", "above"]
    drive(arm, "move down a lot", "move down")
    assert [h.key for h in grasp_guidance(arm.state(), spoon)] == ["roll_ok", "around"]
    drive(arm, "close the gripper")
    assert [h.key for h in grasp_guidance(arm.state(), spoon)] == ["gripping"]
    drive(arm, "move up")
    assert [h.key for h in grasp_guidance(arm.state(), view_of(arm, "spoon"))] == ["holding"]


def test_the_move_down_it_suggests_is_the_one_the_arm_makes_and_reaches_around(arm):
    """Tried in tmux: "Fingers 9 mm above the spoon: move down" took three "move down"s of 3-4 mm;
    the hint now names the magnitude whose step (eq. 1, as the arm makes it) does not overshoot."""
    arm.reset(object_name="spoon")
    drive(arm, "tilt down", "tilt down a little", "tilt down a little", "rotate left more")
    drive(arm, "move left a lot", "move forward", "move right a little", "move forward a little")
    drive(arm, "move right a little", "move down a lot")
    spoon = view_of(arm, "spoon")
    said = []
    for _ in range(4):
        (where,) = [h for h in grasp_guidance(arm.state(), spoon) if h.key != "roll_ok"]
        if where.key != "above":
            break
        phrase = render_guidance("above", where.params).split("'")[1]
        said.append(phrase)
        before = arm.state().tool_xyz[2]
        drive(arm, phrase)
        assert before - arm.state().tool_xyz[2] == pytest.approx(
            where.params["step_cm"] / 100, abs=5e-4
        )
    assert where.key == "around", said
    assert said[0] != "move down" and len(said) <= 2, said


FOLLOW_UP = {"around": "close the gripper", "table_close": "close the gripper",
             "gripping": "move up"}  # fmt: skip
"""The hints that end in an instruction rather than a quoted phrase."""


@pytest.mark.parametrize("name", OBJECTS)
def test_a_newcomer_who_says_only_what_the_arm_panel_says_grasps_every_object(arm, name):
    """From home, each command is the first phrase the panel quotes (or its closing advice):
    every object is grasped and lifted, no move is refused, within 16 commands."""
    arm.reset(object_name=name)
    said = follow_the_panel(arm, name, limit=16)
    assert arm.grasp_status().success, said


def follow_the_panel(arm: PyBulletArm, name: str, limit: int) -> list[str]:
    """Say the first phrase the panel quotes (or its closing advice) until the object is held;
    every one of them must be a move the arm makes."""
    said: list[str] = []
    while arm.state().holding != name:
        assert len(said) < limit, said
        hints = grasp_guidance(arm.state(), view_of(arm, name), others_on_table(arm, name))
        texts = [render_guidance(h.key, h.params) for h in hints]
        quoted = [t.split("'")[1] for t in texts if "'" in t]
        said.append(quoted[0] if quoted else FOLLOW_UP[hints[-1].key])
        (command,) = CommandParser().parse(said[-1]).commands
        result = arm.execute(plan(command, arm.state(), arm.object_position()))
        assert result.ok, (said, texts, result.reason, result.detail)
    return said


@pytest.mark.parametrize("start", [("move down a lot",), ("move down a lot", "move up a little")])
@pytest.mark.parametrize("name", OBJECTS)
def test_after_a_plunge_to_the_table_the_panel_still_quotes_only_moves_the_arm_makes(
    arm, name, start
):
    """Tried in tmux: after "move down a lot" from home (the clip: fingers 1.9 cm over the
    table, 45° down) the panel said "Say 'tilt down' (27°)" and the arm refused it: the fingers
    would hit the table. A turn is now quoted only as far as the arm would make it without
    pushing any object on the table (the comb lies under home: a tilt quoted for the tweezers
    pushed it), and when not even "a little" fits the panel says to move up first."""
    arm.reset(object_name=name)
    drive(arm, *start)
    said = follow_the_panel(arm, name, limit=20)
    assert arm.grasp_status().success, said
    if name == "clip" and len(start) == 1:
        assert said[0] == "move up", said


def test_a_close_beside_the_object_is_a_miss_that_says_why(arm):
    arm.reset(object_name="comb")
    drive(arm, "tilt down", "tilt down a little", "tilt down a little")
    drive(arm, "move left six centimetres", "move down ten centimetres", "move down a little")
    drive(arm, "close the gripper")
    hints = grasp_guidance(arm.state(), view_of(arm, "comb"))
    assert [h.key for h in hints] == ["missed", "reopen"]
    assert hints[0].params["cause"] == "beside"


def test_the_top_view_shows_the_object_and_the_jaw_line_at_80x24(arm):
    arm.reset(object_name="spoon")
    top, front = top_and_front(GripperView.of(arm.state()), view_of(arm, "spoon"), 30, 20)
    styles = {str(span.style) for span in top.spans}
    assert LAYER_STYLES[OBJECT - 1] in styles and LAYER_STYLES[JAW - 1] in styles
    assert len(top.plain.split("\n")) + len(front.plain.split("\n")) == 20
    assert max(len(line) for line in (top.plain + "\n" + front.plain).split("\n")) == 30


def test_the_top_view_names_the_objects_in_it_and_never_hides_the_fingers(arm):
    """Tried in tmux: the dim shapes of the other objects were nameless, so "the comb" in a hint
    came out of nowhere."""
    arm.reset(object_name="tweezers")
    tweezers = view_of(arm, "tweezers")
    others = others_on_table(arm, "tweezers")
    top, front = top_and_front(GripperView.of(arm.state()), tweezers, 38, 28, others)
    assert all(name in top.plain for name in ("tweezers", "comb", "clip"))
    assert "tweezers" not in front.plain
    drive(arm, "move right a lot", "move down a lot")  # close up: the fingers fill the view
    gripper = GripperView.of(arm.state())
    for cols, rows in ((38, 28), (20, 12), (60, 30)):
        bare, _ = top_and_front(gripper, tweezers, cols, rows)
        named, _ = top_and_front(gripper, tweezers, cols, rows, others)
        fingers = _cells(bare, LAYER_STYLES[FINGER - 1])
        assert fingers and fingers <= _cells(named, LAYER_STYLES[FINGER - 1]), (cols, rows)


def _cells(text, style: str) -> set[tuple[int, int]]:
    """The (row, column) of every character drawn in ``style``."""
    return {
        (row, col)
        for row, line in enumerate(text.split())
        for span in line.spans
        if str(span.style) == style
        for col in range(span.start, span.end)
    }


def test_fingertips_just_over_the_handle_are_above_it_not_around_it(arm):
    """Issue 17, tried in tmux: at 7 mm the guidance said "around", and the close slid over the
    5.9 mm handle; the pads must reach below its top to pinch it."""
    arm.reset(object_name="spoon")
    drive(arm, "tilt down", "tilt down a little", "tilt down a little", "rotate left more")
    x, y, _ = arm.object_position()
    assert arm.move_to((x, y, 0.03)).ok and arm.move_to((x, y, 0.007)).ok
    spoon = view_of(arm, "spoon")
    assert [h.key for h in grasp_guidance(arm.state(), spoon)] == ["roll_ok", "above"]
    drive(arm, "close the gripper")
    hints = grasp_guidance(arm.state(), spoon)
    assert hints[0].key == "missed" and hints[0].params["cause"] == "above"
