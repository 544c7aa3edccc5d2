"""The orientation predictor on a hand-made history: own grasps first, then everyone's."""

from __future__ import annotations

import pytest

from assistant.errors import NotFittedError
from assistant.learning.orientation import (
    GraspPose,
    OrientationPredictor,
    axial_mean_deg,
    final_pose,
    roll_turn_deg,
)

HISTORY = [
    GraspPose("ann", "spoon", -88.0, 20.0),
    GraspPose("ann", "spoon", -84.0, 30.0),
    GraspPose("bob", "spoon", -60.0, -80.0),
    GraspPose("bob", "key", -90.0, 85.0),
    GraspPose("cy", "key", -80.0, -95.0),
]


def test_the_users_own_grasps_come_first():
    p = OrientationPredictor().fit(HISTORY).predict("ann", "spoon")
    assert p is not None and p.source == "own" and p.grasps == 2
    assert p.pitch_deg == pytest.approx(-86.0)
    assert p.roll_deg == pytest.approx(25.0)


def test_everyones_grasps_when_the_user_has_none_of_the_object():
    p = OrientationPredictor().fit(HISTORY).predict("dan", "key")
    assert p is not None and p.source == "everyone" and p.grasps == 2
    assert p.pitch_deg == pytest.approx(-85.0)
    # 85° and −95° put the two pads in the same places: the mean is 85°, not a perpendicular −5°.
    assert p.roll_deg == pytest.approx(85.0)


def test_a_pitch_read_a_hair_past_the_limit_is_not_predicted_past_it():
    history = [GraspPose("a", "key", -90.0003, 12.04), GraspPose("b", "key", -90.0001, 12.16)]
    p = OrientationPredictor().fit(history).predict("c", "key")
    assert p is not None and (p.pitch_deg, p.roll_deg) == (-90.0, 12.1)


def test_min_own_sets_how_many_own_grasps_are_enough():
    p = OrientationPredictor(min_own=3).fit(HISTORY).predict("ann", "spoon")
    assert p is not None and p.source == "everyone" and p.grasps == 3
    assert p.pitch_deg == pytest.approx((-88 - 84 - 60) / 3, abs=0.05)


def test_no_grasp_of_the_object_no_prediction_and_unfitted_is_an_error():
    assert OrientationPredictor().fit(HISTORY).predict("ann", "clip") is None
    with pytest.raises(NotFittedError, match="fit"):
        OrientationPredictor().predict("ann", "spoon")


def test_axial_mean_and_the_shortest_turn():
    assert axial_mean_deg([170.0, -170.0]) == pytest.approx(0.0)  # −10° and 10° modulo 180°
    assert axial_mean_deg([80.0, -80.0]) == pytest.approx(-90.0)  # 80° and 100°: 90° ≡ −90°
    with pytest.raises(ValueError, match="no mean direction"):
        axial_mean_deg([0.0, 90.0])
    assert roll_turn_deg(150.0, -20.0) == pytest.approx(10.0)  # to 160°, not −170° the long way


def _pose(pitch: float, j1: float, j5: float, xy: tuple[float, float] = (0.35, 0.0)) -> dict:
    return {
        "pitch_deg": pitch,
        "roll_deg": j5,
        "joints_deg": [j1, 40.0, -70.0, pitch, j5],
        "tool_xyz": [*xy, 0.01],
    }


def test_final_pose_is_the_last_close_its_roll_from_the_world_axis_and_where_it_closed():
    commands = [
        {"primitive": "C", "pose_after": _pose(-70.0, 0.0, 5.0)},
        {"primitive": "O", "pose_after": _pose(-70.0, 0.0, 5.0)},
        {"primitive": "C", "pose_after": _pose(-89.0, -20.0, 32.0, (0.33, 0.01))},
        {"primitive": "U", "pose_after": _pose(-89.5, -20.0, 32.0)},
    ]
    pitch, roll, offset, height = final_pose(commands, (0.35, 0.0, 0.005))
    assert (pitch, roll) == (-89.0, 12.0)  # J1 + J5: the base turned −20°, the wrist 32°
    assert offset == pytest.approx((-0.02, 0.01))
    assert height == pytest.approx(0.005)  # the tool closed at 1 cm, the centre at 5 mm
    assert final_pose(commands[3:]) == (-89.5, 12.0, (0.0, 0.0), None)
    assert final_pose([]) is None


def test_the_offset_where_grasps_ended_is_averaged_with_the_orientation():
    history = [
        GraspPose("a", "spoon", -90.0, 10.0, (-0.02, 0.004)),
        GraspPose("b", "spoon", -88.0, 14.0, (-0.016, 0.0)),
    ]
    p = OrientationPredictor().fit(history).predict("c", "spoon")
    assert p is not None and p.offset_xy_m == pytest.approx((-0.018, 0.002))
    assert p.to_dict()["offset_xy_m"] == [-0.018, 0.002]


def test_the_height_is_above_most_earlier_closes_by_their_spread():
    """Issue 18: the endpoint's height is learned from where earlier grasps closed, as the
    paper's 2.3 cm was, with their spread as the margin (mean + one standard deviation)."""
    history = [
        GraspPose("a", "clip", -90.0, 0.0, (0.0, 0.0), 0.001),
        GraspPose("b", "clip", -90.0, 0.0, (0.0, 0.0), 0.003),
        GraspPose("c", "clip", -90.0, 0.0, (0.0, 0.0), None),  # no object position logged
        GraspPose("a", "key", -90.0, 0.0, (0.0, 0.0), -0.002),
    ]
    p = OrientationPredictor().fit(history).predict("d", "clip")
    assert p is not None and p.height_m == pytest.approx(0.003)  # 2 mm ± 1 mm
    assert p.to_dict()["height_m"] == 0.003
    own = OrientationPredictor().fit(history).predict("a", "key")
    assert own is not None and own.height_m == pytest.approx(-0.002)  # one grasp: its own
    unknown = OrientationPredictor().fit(history[2:3]).predict("d", "clip")
    assert (
        unknown is not None and unknown.height_m is None and unknown.to_dict()["height_m"] is None
    )
