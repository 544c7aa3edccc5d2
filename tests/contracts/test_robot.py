"""The ``Robot`` protocol's contract, the same cases on the fake arm and the simulated A255.

``FakeRobot`` stands in for the arm in the dialogue's tests, so where it does not behave as the
arm does, the fake is what is wrong (issue 31).
"""

from __future__ import annotations

import threading
from collections.abc import Iterator

import pytest

from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.types import REASONS, ActionResult, Robot, RobotAction, RobotState
from tests.contracts.protocols import assert_implements
from tests.fakes import FakeRobot

TOOL_TOLERANCE_M = 0.002
"""How near the asked displacement a small translation leaves the tool, metres."""
SMALL = RobotAction("translate", delta_xyz=(0.0, 0.0, -0.02))
FAR = {
    "translate": RobotAction("translate", delta_xyz=(1.0, 0.0, 0.0)),
    "move_to": RobotAction("move_to", target_xyz=(1.0, 0.0, 0.1)),
}
"""Moves to a point a metre from the base: far out of the A255's reach."""
TURN = RobotAction("rotate", joint="roll", delta_deg=10.0)


@pytest.fixture(scope="module")
def arm() -> Iterator[PyBulletArm]:
    with PyBulletArm(gui=False, realtime=False) as a:
        yield a


@pytest.fixture(params=["fake", "pybullet"])
def robot(request: pytest.FixtureRequest) -> Robot:
    """Each implementation, reset with the spoon as the target."""
    robot: Robot = FakeRobot() if request.param == "fake" else request.getfixturevalue("arm")
    robot.reset(object_name="spoon")
    return robot


def _same(a: RobotState, b: RobotState) -> bool:
    """The same state, as the session log records it."""
    return a.to_dict() == b.to_dict()


def test_has_the_protocols_methods_and_parameters(robot: Robot) -> None:
    assert_implements(robot, Robot)


def test_reset_returns_the_home_state_with_the_object_set(robot: Robot) -> None:
    home = robot.reset(object_name="spoon")
    assert isinstance(home, RobotState) and _same(robot.state(), home)
    assert home.sim_time_s == 0.0 and home.holding is None and home.gripping is None
    assert home.opening_m > 0.05  # open
    assert robot.object_position() == robot.object_position("spoon")
    assert robot.execute(SMALL).ok and not _same(robot.state(), home)
    assert _same(robot.reset(object_name="key"), home)
    assert robot.object_position() == robot.object_position("key")


def test_state_and_object_position_have_their_types_and_shapes(robot: Robot) -> None:
    state = robot.state()
    assert isinstance(state, RobotState)
    assert isinstance(state.joints_deg, tuple) and len(state.joints_deg) == 5
    assert isinstance(state.tool_xyz, tuple) and len(state.tool_xyz) == 3
    numbers = (*state.joints_deg, *state.tool_xyz, state.pitch_deg, state.roll_deg)
    assert all(isinstance(v, float) for v in (*numbers, state.opening_m, state.sim_time_s))
    where = robot.object_position()
    assert isinstance(where, tuple) and len(where) == 3
    assert all(isinstance(v, float) for v in where)
    assert 0.0 <= where[2] < 0.05  # on the table


@pytest.mark.parametrize("delta", [(0.0, 0.0, -0.02), (0.0, 0.02, 0.0), (0.02, 0.0, 0.0)])
def test_a_small_translation_moves_the_tool_by_about_as_much(
    robot: Robot, delta: tuple[float, float, float]
) -> None:
    before = robot.state()
    result = robot.execute(RobotAction("translate", delta_xyz=delta))
    assert isinstance(result, ActionResult)
    assert result.ok and result.reason is None and result.duration_s > 0.0
    assert _same(result.before, before) and _same(result.after, robot.state())
    moved = [b - a for a, b in zip(before.tool_xyz, result.after.tool_xyz, strict=True)]
    assert moved == pytest.approx(delta, abs=TOOL_TOLERANCE_M)
    assert result.after.pitch_deg == pytest.approx(before.pitch_deg, abs=1.0)


@pytest.mark.parametrize("kind", sorted(FAR))
def test_a_move_far_out_of_reach_is_refused_and_moves_nothing(robot: Robot, kind: str) -> None:
    before = robot.state()
    result = robot.execute(FAR[kind])
    assert not result.ok and result.reason == "out_of_reach" and result.reason in REASONS
    assert _same(result.before, before) and _same(result.after, before)
    assert _same(robot.state(), before) and result.duration_s == 0.0


@pytest.mark.parametrize("name", ["small", *sorted(FAR)])
def test_check_moves_nothing_and_gives_the_verdict_execute_would(robot: Robot, name: str) -> None:
    action = SMALL if name == "small" else FAR[name]
    before = robot.state()
    checked = robot.check(action)
    assert isinstance(checked, ActionResult)
    assert _same(checked.before, before) and _same(checked.after, before)
    assert _same(robot.state(), before)
    made = robot.execute(action)
    assert (checked.ok, checked.reason) == (made.ok, made.reason)


@pytest.mark.parametrize("first", ["turn", "far"])
def test_check_after_actions_made_first_moves_nothing_and_gives_their_verdict(
    robot: Robot, first: str
) -> None:
    """``check(action, after=...)``: the verdict of making ``after`` and then ``action``."""
    after = (TURN,) if first == "turn" else (FAR["translate"],)
    before = robot.state()
    checked = robot.check(SMALL, after=after)
    assert isinstance(checked, ActionResult)
    assert _same(checked.after, before) and _same(robot.state(), before)
    made = [robot.execute(a) for a in after]
    refused = [m for m in made if not m.ok]
    then = refused[0] if refused else robot.check(SMALL)
    assert (checked.ok, checked.reason) == (then.ok, then.reason)


def test_stop_from_another_thread_is_safe_when_idle(robot: Robot) -> None:
    before = robot.state()
    other = threading.Thread(target=robot.stop)
    other.start()
    other.join(timeout=5.0)
    assert not other.is_alive()
    assert _same(robot.state(), before)
    assert robot.execute(SMALL).ok  # a stop while idle does not stop the next motion
