"""Issue 16: what a newcomer hits, each through the real parser, PyBullet arm and session log."""

from __future__ import annotations

import pytest

from assistant.app import build_assistant
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.sessions import load_session


@pytest.fixture(scope="module")
def arm():
    with PyBulletArm() as a:
        yield a


def _session(arm, tmp_path, object_name="spoon", **kwargs):
    kwargs.setdefault("session_path", tmp_path / "s.jsonl")
    return build_assistant(
        object_name=object_name, user="ana", robot=arm, users_dir=tmp_path / "users", **kwargs
    )


# --- 1. magnitudes -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("object_name", "said", "axis", "sign"),
    [("spoon", "move left a lot", 1, 1), ("key", "move forward a lot", 0, 1)],
)
def test_a_lot_toward_the_object_stops_short_of_it(arm, tmp_path, object_name, said, axis, sign):
    """Default motion: "a lot" toward the object goes 90 % of the way along that direction."""
    assistant = _session(arm, tmp_path, object_name)
    start = arm.state().tool_xyz
    target = arm.object_position()
    offset = sign * (target[axis] - start[axis])
    assert offset > 0
    reply = assistant.handle_text(said)
    assert reply.results[0].ok
    moved = sign * (arm.state().tool_xyz[axis] - start[axis])
    assert moved == pytest.approx(0.9 * offset, abs=0.002)
    assistant.finish()
    session = load_session(tmp_path / "s.jsonl")
    assert session.start["motion"] == "toward"


def test_paper_motion_is_eq1_read_literally_and_logged(arm, tmp_path):
    assistant = _session(arm, tmp_path, "spoon", motion="paper")
    start = arm.state().tool_xyz
    d = sum((a - b) ** 2 for a, b in zip(start, arm.object_position(), strict=True)) ** 0.5
    assistant.handle_text("move left a lot")
    assert arm.state().tool_xyz[1] - start[1] == pytest.approx(0.9 * d, abs=0.002)
    assert arm.state().tool_xyz[1] > arm.object_position()[1]  # past the spoon
    assistant.finish()
    assert load_session(tmp_path / "s.jsonl").start["motion"] == "paper"
