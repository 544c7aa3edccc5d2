"""The gripper's shape in the world: its corner points, collision boxes and the jaws' footprint.

The planner (``trajectory``) checks the corners against the table and the robot's base; the arm
asks the physics whether the boxes touch an object (``ArmBodies.object_near``) and what lies
under the footprint (``ArmBodies.gap_to``). Pure maths: no simulator here.
"""

from __future__ import annotations

import math

from assistant.robot import kinematics as kin
from assistant.robot.types import Vec3


def gripper_points(
    joints_deg: tuple[float, ...], opening_m: float
) -> tuple[list[Vec3], list[Vec3]]:
    """World corner points of the fingertips and of the rest of the gripper (fingers and palm).

    Returns:
        (fingertip corners, other corners): the first may go down to ``FINGERTIP_CLEARANCE_M``.
    """
    pose = kin.forward(joints_deg)
    a, j, s = pose.axis, pose.jaw, pose.side
    w = pose.wrist_xyz

    def at(hx: float, hy: float, hz: float) -> Vec3:
        # hz along the tool axis from the wrist-pitch axis, hy along the jaw, hx the third axis.
        return (
            w[0] + hx * s[0] + hy * j[0] + hz * a[0],
            w[1] + hx * s[1] + hy * j[1] + hz * a[1],
            w[2] + hx * s[2] + hy * j[2] + hz * a[2],
        )

    half = opening_m / 2.0
    outer = half + kin.FINGER_THICKNESS_M
    hw = kin.FINGER_WIDTH_M / 2.0
    tip = kin.TOOL_LENGTH_M
    root = kin.WRIST_TO_FLANGE_M + kin.PALM_LENGTH_M
    tips = [(at(hx, hy, tip)) for hx in (-hw, hw) for hy in (-outer, -half, half, outer)]
    others = [at(hx, hy, root) for hx in (-hw, hw) for hy in (-outer, outer)]
    flange = kin.WRIST_TO_FLANGE_M
    others += [
        at(hx, hy, hz) for hx in (-0.015, 0.015) for hy in (-0.045, 0.045) for hz in (flange, root)
    ]
    return tips, others


Box = tuple[Vec3, tuple[float, float, float, float], Vec3]
"""An oriented box: centre (metres), orientation (quaternion x, y, z, w), half extents."""


FOOTPRINT_THICKNESS_M = 0.001
"""The jaws' footprint (``jaw_footprint``) is a slab this thin."""


def jaw_footprint(joints_deg: tuple[float, ...], top_z: float) -> Box:
    """The ground the open jaws span, as a flat box whose top is at ``top_z``: what lies under
    it is what a close could have caught (the object's own top there, not its highest point).

    >>> centre, quat, half = jaw_footprint((0, 90, 0, -90, 0), 0.01)
    >>> round(centre[2], 4), tuple(round(v, 4) for v in half)
    (0.0095, (0.036, 0.009, 0.0005))
    """
    pose = kin.forward(joints_deg)
    yaw = math.atan2(pose.jaw[1], pose.jaw[0])
    half = (kin.MAX_OPENING_M / 2 + kin.FINGER_THICKNESS_M, kin.FINGER_WIDTH_M / 2,
            FOOTPRINT_THICKNESS_M / 2)  # fmt: skip
    x, y, _ = pose.xyz
    quat = (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))
    return ((x, y, top_z - half[2]), quat, half)


def gripper_boxes(joints_deg: tuple[float, ...], opening_m: float) -> tuple[Box, ...]:
    """The two fingers and the palm as oriented boxes in the world, for a query of the physics'
    collision shapes (the same corners as :func:`gripper_points`, whole rather than sampled).

    >>> [tuple(round(v, 4) for v in half) for _, _, half in gripper_boxes((0, 90, 0, -90, 0), 0.06)]
    [(0.009, 0.003, 0.03), (0.009, 0.003, 0.03), (0.015, 0.045, 0.015)]
    """
    pose = kin.forward(joints_deg)
    a, j, s = pose.axis, pose.jaw, pose.side
    if _det(s, j, a) < 0:  # a right-handed frame for the quaternion; a box does not care
        s = (-s[0], -s[1], -s[2])
    w = pose.wrist_xyz
    quat = _quaternion(s, j, a)

    def centre(hy: float, hz: float) -> Vec3:
        return (
            w[0] + hy * j[0] + hz * a[0],
            w[1] + hy * j[1] + hz * a[1],
            w[2] + hy * j[2] + hz * a[2],
        )

    root = kin.WRIST_TO_FLANGE_M + kin.PALM_LENGTH_M
    finger_mid = (root + kin.TOOL_LENGTH_M) / 2.0
    finger_half = (
        kin.FINGER_WIDTH_M / 2.0,
        kin.FINGER_THICKNESS_M / 2.0,
        (kin.TOOL_LENGTH_M - root) / 2.0,
    )
    across = opening_m / 2.0 + kin.FINGER_THICKNESS_M / 2.0
    palm_half = (0.015, 0.045, kin.PALM_LENGTH_M / 2.0)
    return (
        (centre(-across, finger_mid), quat, finger_half),
        (centre(across, finger_mid), quat, finger_half),
        (centre(0.0, (kin.WRIST_TO_FLANGE_M + root) / 2.0), quat, palm_half),
    )


def _det(x: Vec3, y: Vec3, z: Vec3) -> float:
    return (
        x[0] * (y[1] * z[2] - y[2] * z[1])
        - y[0] * (x[1] * z[2] - x[2] * z[1])
        + z[0] * (x[1] * y[2] - x[2] * y[1])
    )


def _quaternion(x: Vec3, y: Vec3, z: Vec3) -> tuple[float, float, float, float]:
    """The rotation whose matrix has columns x, y, z (orthonormal, right-handed), as x, y, z, w."""
    m = ((x[0], y[0], z[0]), (x[1], y[1], z[1]), (x[2], y[2], z[2]))
    trace = m[0][0] + m[1][1] + m[2][2]
    if trace > 0.0:
        k = 2.0 * math.sqrt(trace + 1.0)
        return ((m[2][1] - m[1][2]) / k, (m[0][2] - m[2][0]) / k, (m[1][0] - m[0][1]) / k, k / 4.0)
    i = max(range(3), key=lambda n: m[n][n])
    jj, kk = (i + 1) % 3, (i + 2) % 3
    k = 2.0 * math.sqrt(1.0 + m[i][i] - m[jj][jj] - m[kk][kk])
    q = [0.0, 0.0, 0.0, (m[kk][jj] - m[jj][kk]) / k]
    q[i] = k / 4.0
    q[jj] = (m[jj][i] + m[i][jj]) / k
    q[kk] = (m[kk][i] + m[i][kk]) / k
    return (q[0], q[1], q[2], q[3])
