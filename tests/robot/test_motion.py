"""Eq. 1 as a pure function: every primitive's direction and size, the floor, explicit values."""

from __future__ import annotations

import math

import pytest

from assistant.language.types import MAGNITUDE_FACTORS, Command, Magnitude
from assistant.robot.motion import AXES, FLOOR_M, plan
from assistant.robot.types import RobotState

STATE = RobotState((0.0, 60.0, -40.0, -90.0, 0.0), (0.30, 0.05, 0.12), -90.0, 0.0, 0.06)
OBJECT = (0.26, -0.02, 0.004)
D = math.dist(STATE.tool_xyz, OBJECT)


@pytest.mark.parametrize("code", sorted(AXES))
@pytest.mark.parametrize("magnitude", list(MAGNITUDE_FACTORS))
def test_translation_is_f_times_d_along_the_users_axis(code: str, magnitude: Magnitude) -> None:
    f = MAGNITUDE_FACTORS[magnitude]
    action = plan(Command(code, magnitude, f), STATE, OBJECT, motion="paper")
    assert action.kind == "translate"
    expected = tuple(u * f * D for u in AXES[code])
    assert all(abs(a - b) < 1e-8 for a, b in zip(action.delta_xyz, expected, strict=True))


def test_user_axes() -> None:
    assert AXES == {
        "L": (0.0, 1.0, 0.0),
        "R": (0.0, -1.0, 0.0),
        "F": (1.0, 0.0, 0.0),
        "B": (-1.0, 0.0, 0.0),
        "U": (0.0, 0.0, 1.0),
        "D": (0.0, 0.0, -1.0),
    }


def test_floor_when_the_gripper_is_at_the_object() -> None:
    at_object = RobotState((0.0,) * 5, (0.26, -0.02, 0.006), -90.0, 0.0, 0.02)
    action = plan(Command("U", Magnitude.VERY_SMALL, 0.1), at_object, OBJECT)
    assert action.delta_xyz == (0.0, 0.0, FLOOR_M)
    assert plan(Command("U"), at_object, OBJECT, floor_m=0.005).delta_xyz == (0.0, 0.0, 0.005)


def test_explicit_distance_overrides_eq1() -> None:
    cmd = Command("B", Magnitude.EXPLICIT, None, distance_m=0.025)
    assert plan(cmd, STATE, OBJECT).delta_xyz == (-0.025, 0.0, 0.0)


@pytest.mark.parametrize(
    ("code", "joint", "sign"),
    [("RL", "roll", 1), ("RR", "roll", -1), ("TU", "pitch", 1), ("TD", "pitch", -1)],
)
@pytest.mark.parametrize("magnitude", list(MAGNITUDE_FACTORS))
def test_rotation_is_f_times_90_degrees(
    code: str, joint: str, sign: int, magnitude: Magnitude
) -> None:
    f = MAGNITUDE_FACTORS[magnitude]
    action = plan(Command(code, magnitude, f), STATE, OBJECT)
    assert (action.kind, action.joint) == ("rotate", joint)
    assert action.delta_deg == pytest.approx(sign * f * 90.0)


def test_explicit_angle_and_gripper() -> None:
    cmd = Command("RR", Magnitude.EXPLICIT, None, angle_deg=45.0)
    assert plan(cmd, STATE, OBJECT).delta_deg == -45.0
    assert plan(Command("O"), STATE, OBJECT).kind == "open"
    assert plan(Command("C"), STATE, OBJECT).kind == "close"


@pytest.mark.parametrize("code", sorted(AXES))
def test_toward_the_object_moves_f_times_its_offset_along_the_axis(code: str) -> None:
    """Issue 16, 1: "a lot" toward the object goes most of the way there, never past it."""
    f = MAGNITUDE_FACTORS[Magnitude.A_LOT]
    action = plan(Command(code, Magnitude.A_LOT, f), STATE, OBJECT)
    offset = [o - t for o, t in zip(OBJECT, STATE.tool_xyz, strict=True)]
    along = sum(u * d for u, d in zip(AXES[code], offset, strict=True))
    size = math.sqrt(sum(d * d for d in action.delta_xyz))
    if along > 0:  # the object lies this way: f x its offset along the axis
        assert size == pytest.approx(f * along, abs=1e-8)
        assert size < along
    else:  # away from it: eq. 1 as written
        assert size == pytest.approx(f * D, abs=1e-8)


def test_an_unknown_motion_mode_is_refused() -> None:
    with pytest.raises(ValueError, match="motion"):
        plan(Command("L"), STATE, OBJECT, motion="literal")
