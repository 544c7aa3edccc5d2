"""Analytic IK/FK of the A255: round trips, the URDF agrees, and every refusal reason."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from assistant.robot import kinematics as kin
from assistant.robot.pybullet_arm import PyBulletArm

_joints = st.tuples(
    st.floats(-150.0, 150.0),
    st.floats(22.0, 88.0),
    st.floats(-103.0, -2.0),
    st.floats(-88.0, 88.0),
    st.floats(-158.0, 158.0),
)


@settings(max_examples=300, deadline=None)
@given(_joints)
def test_ik_inverts_fk_on_the_elbow_up_branch(joints: tuple[float, ...]) -> None:
    pose = kin.forward(joints)
    wrist_r = math.hypot(pose.wrist_xyz[0], pose.wrist_xyz[1])
    sol = kin.inverse(pose.xyz, joints[3], joints[4])
    if wrist_r < kin.WRIST_AXIS_MIN_M:
        assert sol.reason == "singular"
        return
    assert sol.ok, (sol.reason, sol.detail)
    assert sol.joints_deg is not None
    for got, want in zip(sol.joints_deg, joints, strict=True):
        assert abs(kin.wrap_deg(got - want)) < 1e-6
    back = kin.forward(sol.joints_deg)
    assert math.dist(back.xyz, pose.xyz) < 1e-9


@settings(max_examples=100, deadline=None)
@given(_joints)
def test_urdf_conversion_round_trips(joints: tuple[float, ...]) -> None:
    back = kin.urdf_to_crs(kin.crs_to_urdf(joints))
    assert all(abs(a - b) < 1e-9 for a, b in zip(back, joints, strict=True))


def test_fk_matches_the_urdf_in_pybullet() -> None:
    """The analytic model and sim/a255.urdf describe the same arm (TCP and jaw direction)."""
    with PyBulletArm() as arm:
        bodies = arm._bodies
        p = arm._p
        tcp_link = p.getNumJoints(bodies.arm) - 1
        for joints in [
            (0.0, 90.0, 0.0, -90.0, 0.0),
            (30.0, 45.0, -60.0, -90.0, 40.0),
            (-70.0, 70.0, -20.0, 10.0, -120.0),
            (120.0, 25.0, -95.0, 60.0, 150.0),
        ]:
            bodies.set_arm(joints, 0.02)
            pos = p.getLinkState(bodies.arm, tcp_link, computeForwardKinematics=True)[4]
            pose = kin.forward(joints)
            assert math.dist(pos, pose.xyz) < 1e-6
            left = p.getLinkState(bodies.arm, bodies.finger_links[0], computeForwardKinematics=True)
            right = p.getLinkState(
                bodies.arm, bodies.finger_links[1], computeForwardKinematics=True
            )
            jaw = [a - b for a, b in zip(left[4], right[4], strict=True)]
            norm = math.sqrt(sum(v * v for v in jaw))
            assert all(abs(j / norm - w) < 1e-6 for j, w in zip(jaw, pose.jaw, strict=True))


def test_out_of_reach() -> None:
    sol = kin.inverse((0.9, 0.0, 0.3), -20.0, 0.0)
    assert (sol.ok, sol.reason) == (False, "out_of_reach")
    assert "508 mm" in sol.detail


def test_singular_on_the_base_axis() -> None:
    # Pointing forward, the wrist lands on the J1 axis.
    sol = kin.inverse((kin.TOOL_LENGTH_M, 0.0, 0.3), 0.0, 0.0)
    assert (sol.ok, sol.reason) == (False, "singular")


def test_joint_limits_in_the_crs_convention() -> None:
    assert kin.inverse((0.3, 0.0, 0.05), -90.0, 170.0).reason == "joint_limit"
    assert kin.inverse((0.3, 0.0, 0.05), -95.0, 0.0).reason == "joint_limit"
    # Straight down, low and far: the shoulder would have to drop below 20°.
    far = kin.inverse((0.42, 0.0, 0.002), -90.0, 0.0)
    assert far.reason == "joint_limit" and "J2" in far.detail
    # Exactly −90° pitch (the limit) is allowed.
    assert kin.inverse((0.3, 0.0, 0.05), -90.0, 0.0).ok


def test_home_reach_figures_of_the_readme() -> None:
    """sim/README.md: straight down at table height the TCP reaches 0.15..0.40 m."""
    assert kin.inverse((0.39, 0.0, 0.002), -90.0, 0.0).ok
    assert kin.inverse((0.16, 0.0, 0.002), -90.0, 0.0).ok
    assert not kin.inverse((0.41, 0.0, 0.002), -90.0, 0.0).ok
