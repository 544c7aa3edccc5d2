"""A person's orientation prediction from recorded grasps: their own first, then everyone's,
then the seed corpus; wired into ``build_assistant`` and applied by the autonomous move (issue 18).
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from assistant.app import build_assistant
from assistant.config import Config
from assistant.learning.grasp_history import CORPUS_PREFIX, predict_orientation, recorded_grasps
from assistant.learning.orientation import roll_turn_deg, world_roll_deg


def _log(folder: Path, name: str, user: str, obj: str, j1: float, j5: float, xy, grasped=True):
    """A hand-made session log: one close at base turn ``j1``, wrist roll ``j5``, tool at ``xy``
    from the object's centre (the object at the origin)."""
    pose = {
        "joints_deg": [j1, 40.0, -70.0, -90.0, j5],
        "tool_xyz": [xy[0], xy[1], 0.004],
        "pitch_deg": -90.0,
        "roll_deg": j5,
    }
    events = [
        {"type": "session_start", "v": 1, "user": user, "object": obj, "object_xyz": [0, 0, 0]},
        {"type": "command", "v": 1, "index": 0, "primitive": "C", "ok": True, "pose_after": pose},
        {"type": "session_end", "v": 1, "reason": "grasped", "grasped": grasped},
    ]
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{name}.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))


@pytest.fixture
def history(tmp_path: Path) -> tuple[Path, Path]:
    sessions, corpus = tmp_path / "sessions", tmp_path / "corpus"
    _log(sessions / "ann", "ann-spoon-1", "ann", "spoon", -20.0, 30.0, (-0.012, 0.01))
    _log(sessions / "ann", "ann-spoon-2", "ann", "spoon", -20.0, 34.0, (-0.010, 0.012))
    _log(sessions / "ann", "ann-spoon-3", "ann", "spoon", -20.0, 80.0, (0.0, 0.0), grasped=False)
    _log(sessions / "bob", "bob-spoon", "bob", "spoon", 10.0, -60.0, (0.02, 0.0))
    _log(corpus, "ann-spoon", "ann", "spoon", 0.0, -40.0, (0.0, -0.02))
    _log(corpus, "u01-key", "u01", "key", 0.0, 5.0, (0.0, 0.0))
    return sessions, corpus


def test_the_users_own_grasps_first_as_world_rolls_and_where_they_closed(history):
    sessions, corpus = history
    p = predict_orientation("ann", "spoon", sessions, corpus)
    assert p is not None and p.source == "own" and p.grasps == 2  # the failed one is not a grasp
    assert p.roll_deg == pytest.approx(12.0)  # J1 + J5: −20 + 30 and −20 + 34
    assert p.offset_xy_m == pytest.approx((-0.011, 0.011))


def test_everyone_and_the_corpus_for_a_newcomer_whose_corpus_namesake_is_not_them(history):
    sessions, corpus = history
    p = predict_orientation("dan", "spoon", sessions, corpus)
    assert p is not None and p.source == "everyone" and p.grasps == 4
    users = {g.user for g in recorded_grasps("spoon", sessions, corpus)}
    assert users == {"ann", "bob", CORPUS_PREFIX + "ann"}
    assert predict_orientation("u01", "key", sessions, corpus).source == "everyone"
    assert predict_orientation("dan", "clip", sessions, corpus) is None
    assert predict_orientation("dan", "key", None, None) is None


def test_run_predicts_announces_and_records_it_and_no_orient_turns_it_off(history, tmp_path):
    sessions, _ = history
    options = {"user": "ann", "object_name": "spoon", "learner": "offline"}
    dirs = {"sessions_dir": sessions, "users_dir": tmp_path / "users"}
    for orient in (True, False):
        log = tmp_path / f"orient-{orient}.jsonl"
        assistant = build_assistant(Config.of(**options, **dirs, orient=orient, session_path=log))
        try:
            start = json.loads(log.read_text().splitlines()[0])
            notices = [m for m in assistant.notices if m.key == "orientation_predicted"]
            if orient:
                assert assistant.intent.orientation.source == "own"
                # The default settings take the gripper there early (issue 30), and say so.
                assert notices[0].text.startswith("You grasped the spoon twice before: after "
                                                  "your first command")  # fmt: skip
                assert start["orientation"]["roll_deg"] == pytest.approx(12.0)
            else:
                assert assistant.intent.orientation is None and not notices
                assert "orientation" not in start
        finally:
            assistant.finish(reason="quit")
            assistant.robot.close()


def test_the_autonomous_move_ends_in_the_predicted_world_roll_above_where_grasps_closed(
    history, tmp_path
):
    """End to end on the PyBullet arm: the wrist turns before the approach and the base turns
    during it, and the jaw still ends at the predicted world roll (the bug was J5 alone)."""
    sessions, _ = history
    assistant = build_assistant(
        Config.of(
            user="ann",
            object_name="spoon",
            learner="offline",
            record=False,
            sessions_dir=sessions,
            users_dir=tmp_path / "users",
        )
    )
    try:
        hint = assistant.intent.orientation
        observe = assistant.intent.observe

        def approaching(primitive: str, step=None):
            return replace(
                observe(primitive, step),
                stage="T",
                approach=True,
                pitch_deg=hint.pitch_deg,
                roll_deg=hint.roll_deg,
                offset_xy_m=hint.offset_xy_m,
            )

        assistant.intent.observe = approaching  # type: ignore[method-assign]
        reply = assistant.handle_text("move up a little")
        assert any(m.key == "announce_autonomous" for m in reply.messages)
        state = assistant.robot.state()
        assert state.joints_deg[0] != pytest.approx(0.0, abs=1.0)  # the base did turn
        assert roll_turn_deg(world_roll_deg(state.joints_deg), hint.roll_deg) == pytest.approx(
            0.0, abs=1.0
        )
        centre = assistant.robot.object_position()
        assert state.tool_xyz[0] - centre[0] == pytest.approx(hint.offset_xy_m[0], abs=0.002)
        assert state.tool_xyz[1] - centre[1] == pytest.approx(hint.offset_xy_m[1], abs=0.002)
    finally:
        assistant.robot.close()
