"""Refusals move nothing; stop() halts a long move from another thread; blocked motions stop;
the same seed and the same actions give the same final state."""

from __future__ import annotations

import math
import threading
import time

import pytest
from robot_helpers import say

from assistant.errors import SimulationError
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.types import REASONS, ActionResult, RobotAction, RobotState


def _assert_nothing_moved(arm: PyBulletArm, result: ActionResult, reason: str) -> None:
    assert (result.ok, result.reason) == (False, reason), result.detail
    assert reason in REASONS
    assert result.duration_s == 0.0
    assert result.after.joints_deg == result.before.joints_deg
    assert result.after.sim_time_s == result.before.sim_time_s
    assert arm.state().joints_deg == result.before.joints_deg


def _down(arm: PyBulletArm) -> RobotState:
    arm.reset(object_name="comb")
    assert arm.execute(RobotAction("rotate", joint="pitch", delta_deg=-45.0)).ok
    return arm.state()


def test_out_of_reach(arm: PyBulletArm) -> None:
    _down(arm)
    result = arm.move_to((0.9, 0.0, 0.1))
    _assert_nothing_moved(arm, result, "out_of_reach")


def test_joint_limits(arm: PyBulletArm) -> None:
    _down(arm)
    # Already pointing straight down (J4 = −90°, its limit): tilting further is refused.
    _assert_nothing_moved(arm, say(arm, "TD:s"), "joint_limit")
    assert say(arm, "RL:a").ok and say(arm, "RL:m").ok  # roll 135°
    _assert_nothing_moved(arm, say(arm, "RL:m"), "joint_limit")  # 189° > 160°
    # Behind the robot: J1 beyond ±155°.
    _assert_nothing_moved(arm, arm.move_to((-0.25, 0.05, 0.2)), "joint_limit")


def test_table_collision(arm: PyBulletArm) -> None:
    _down(arm)
    assert arm.move_to((0.2, 0.0, 0.02)).ok  # above bare table
    _assert_nothing_moved(arm, say(arm, "D:30"), "table_collision")
    # Tilting down swings the fingertips about the wrist, here into the table.
    arm.reset()
    assert say(arm, "TU:25").ok  # 20° below horizontal
    assert arm.move_to((0.35, 0.0, 0.04)).ok
    _assert_nothing_moved(arm, say(arm, "TD:45"), "table_collision")


def test_singular_near_the_base_axis(arm: PyBulletArm) -> None:
    arm.reset()
    assert say(arm, "TU:135").ok  # pointing up
    _assert_nothing_moved(arm, say(arm, "B:250"), "singular")


def test_invalid_actions(arm: PyBulletArm) -> None:
    arm.reset()
    _assert_nothing_moved(arm, arm.execute(RobotAction("translate")), "invalid")
    _assert_nothing_moved(arm, arm.execute(RobotAction("rotate", delta_deg=10.0)), "invalid")
    nan = RobotAction("translate", delta_xyz=(math.nan, 0.0, 0.0))
    _assert_nothing_moved(arm, arm.execute(nan), "invalid")


def test_blocked_when_pressing_on_an_object(arm: PyBulletArm) -> None:
    _down(arm)
    comb = arm.object_position("comb")
    assert arm.move_to((comb[0], comb[1], 0.03)).ok
    assert say(arm, "C").ok
    result = arm.move_to((comb[0], comb[1], 0.0015))
    assert (result.ok, result.reason) == (False, "blocked")
    # Stopped on top of the 4 mm comb, which was not pushed into the table.
    assert 0.003 < result.after.tool_xyz[2] < 0.006
    assert arm.object_position("comb")[2] == pytest.approx(comb[2], abs=0.0005)


def test_stop_from_another_thread_halts_a_long_move() -> None:
    with PyBulletArm(linear_speed_m_s=0.02) as arm:
        start = arm.state().tool_xyz
        results: list[ActionResult] = []
        mover = threading.Thread(
            target=lambda: results.append(arm.execute(RobotAction("translate", (0, 0.15, 0))))
        )
        mover.start()
        deadline = time.monotonic() + 5.0
        while arm.state().sim_time_s < 2.0 and time.monotonic() < deadline:
            time.sleep(0.002)
        arm.stop()
        mover.join(10.0)
        (result,) = results
        assert (result.ok, result.reason) == (False, "stopped")
        moved = math.dist(result.after.tool_xyz, start)
        assert 0.005 < moved < 0.14
        held = arm.step(120).tool_xyz
        assert math.dist(held, result.after.tool_xyz) < 0.001
        # The flag does not leak into the next motion.
        assert arm.execute(RobotAction("translate", (0, -0.01, 0))).ok


_SEQUENCE = ["TD", "TD:s", "TD:s", "F:m", "RL", "D:a", "L:s", "D:a", "C", "U", "U"]


def _run(seed: int, history: tuple[str, ...] = ()) -> tuple[dict, tuple]:
    with PyBulletArm(start_jitter_m=0.004, start_jitter_deg=5.0) as arm:
        for token in history:  # whatever happened before, reset starts afresh
            say(arm, token)
        arm.reset(seed=seed, object_name="comb")
        for token in _SEQUENCE:
            say(arm, token)
        return arm.state().to_dict(), tuple(arm.object_position(n) for n in arm.object_names())


def test_same_seed_same_final_state() -> None:
    first = _run(11)
    assert first == _run(11, history=("TD", "F:a", "C", "O", "RL:a"))
    other = _run(12)
    assert other[1] != first[1]


def test_reset_restores_the_start() -> None:
    with PyBulletArm() as arm:
        home = arm.state()
        comb = arm.object_position("comb")
        for token in _SEQUENCE:
            say(arm, token)
        again = arm.reset(object_name="key")
        assert again.joints_deg == home.joints_deg
        assert arm.object_position("comb") == comb
        assert arm.target_object == "key"
        assert again.sim_time_s == 0.0


def test_unknown_object_names_list_the_candidates(arm: PyBulletArm) -> None:
    with pytest.raises(ValueError, match=r"no object 'fork'.*'comb'"):
        arm.reset(object_name="fork")
    with pytest.raises(ValueError, match=r"no object 'fork'"):
        arm.object_position("fork")


def test_gui_without_a_display_is_a_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(SimulationError, match="needs a display"):
        PyBulletArm(gui=True)


def test_closed_arm_refuses_work() -> None:
    arm = PyBulletArm()
    arm.close()
    arm.close()
    with pytest.raises(SimulationError, match="closed"):
        arm.execute(RobotAction("open"))


def test_two_arms_coexist() -> None:
    with PyBulletArm() as a, PyBulletArm() as b:
        assert a.execute(RobotAction("translate", (0.0, 0.0, -0.03))).ok
        assert b.state().tool_xyz == pytest.approx((0.30, 0.0, 0.16), abs=0.0005)
        assert a.state().tool_xyz[2] == pytest.approx(0.13, abs=0.0005)


def test_an_approach_through_a_point_above_comes_down_without_touching_the_object(
    arm: PyBulletArm,
) -> None:
    """From a person's tilted pose beside the spoon, the slanting line down to a learned grasp
    height sweeps the open fingers through the spoon; through 2.3 cm above that point, then
    straight down, it does not, and the spoon stays put. From the point above, it is one line."""
    arm.reset(object_name="spoon")
    for action in (
        RobotAction("translate", delta_xyz=(-0.005, 0.153, -0.14)),  # beside and low, at -45°
        RobotAction("rotate", joint="roll", delta_deg=45.57),
    ):
        assert arm.execute(action).ok
    low = (0.26, 0.1842, 0.0043)
    above = (0.26, 0.1842, 0.027)
    slanting = RobotAction("move_to", target_xyz=low, pitch_deg=-89.4)
    assert arm.check(slanting).reason == "object_collision"
    down = RobotAction("move_to", target_xyz=low, pitch_deg=-89.4, via_xyz=above)
    assert arm.check(down).ok
    where = arm.object_position()
    assert arm.execute(down).ok
    assert arm.state().tool_xyz == pytest.approx(low, abs=0.002)
    assert arm.object_position() == pytest.approx(where, abs=0.001)
    arm.reset(object_name="spoon")
    assert arm.execute(RobotAction("move_to", target_xyz=above, pitch_deg=-89.4)).ok
    assert arm.check(down).ok  # already above: the descent alone
