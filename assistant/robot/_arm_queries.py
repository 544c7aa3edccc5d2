"""What the simulated arm tells without moving: the world now, and whether a motion could be made.

The middle layer of ``PyBulletArm`` (``pybullet_arm``), over its stepping (``_arm_sim``) and
under its motions (``_arm_motion``): every motion is planned and checked whole here, from the
commanded joints, before the simulator is touched, so ``check`` gives the refusal ``execute``
would, and a refusal moves nothing.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator, Sequence
from dataclasses import replace

from assistant.robot import kinematics as kin
from assistant.robot import trajectory as traj
from assistant.robot._arm_sim import ArmSimulation
from assistant.robot.grasping import grasp_check, grasp_status_of, jaw_yaw_deg
from assistant.robot.gripper_geometry import (
    FOOTPRINT_THICKNESS_M,
    gripper_boxes,
    gripper_points,
    jaw_footprint,
)
from assistant.robot.scene import Scene
from assistant.robot.types import ActionResult, GraspStatus, RobotAction, RobotState, Vec3


class ArmQueries(ArmSimulation):
    """The arm's queries of the world and its whole-motion checks (planning moves nothing)."""

    _scene: Scene
    _target: str
    _snapshot: RobotState
    _q_cmd: tuple[float, ...]
    _linear_speed: float
    _joint_speeds: tuple[float, ...]

    def state(self) -> RobotState:
        """The arm now; during a motion in another thread, the latest snapshot (≤ 50 ms old)."""
        if self._lock.acquire(blocking=False):
            try:
                with self._sim():
                    self._snapshot = self._read_state()
            finally:
                self._lock.release()
        return self._snapshot

    def object_names(self) -> tuple[str, ...]:
        """The scene's objects, in the order of ``sim/scene.toml``."""
        return self._scene.names()

    @property
    def target_object(self) -> str:
        """The object the session is about (set by ``reset``)."""
        return self._target

    def object_position(self, name: str | None = None) -> Vec3:
        """The geometric centre of an object now (the target object when ``name`` is None)."""
        with self._sim():
            return self._bodies.object_pose(name or self._target)[0]

    def object_yaw_deg(self, name: str | None = None) -> float:
        """The yaw of an object's long axis now, degrees in [−180, 180)."""
        with self._sim():
            return self._bodies.object_pose(name or self._target)[1]

    def jaw_yaw_deg(self) -> float:
        """The direction of the line between the finger pads seen from above, degrees [−90, 90)."""
        return jaw_yaw_deg(self.state().joints_deg)

    def grasp_yaw_error_deg(self, name: str | None = None) -> float:
        """How far to roll so the jaw crosses the object's long axis, degrees in [−90, 90).

        Positive means "rotate left" (RL) when the gripper points down.
        """
        want = self.object_yaw_deg(name) + 90.0
        return (want - self.jaw_yaw_deg() + 90.0) % 180.0 - 90.0

    def grasp_status(self) -> GraspStatus:
        """Physical grasp check: both finger pads touch the object and it rose ≥ 1 cm."""
        with self._sim():
            return grasp_status_of(self._bodies, self._target)

    def check(self, action: RobotAction, *, after: Sequence[RobotAction] = ()) -> ActionResult:
        """Plan ``action`` whole, as ``execute`` would, and say whether it could be made.

        Nothing moves: ``ok`` with ``after`` equal to ``before``, or the refusal ``execute``
        would give. The dialogue asks this before it announces an autonomous move and before it
        shows a prediction, so neither offers what the arm would refuse. ``after``: actions made
        first (the wrist's turn before the approach), from whose end ``action`` is planned: a
        turn moves the fingers, so an approach checked from before it is not the one made.
        """
        with self._sim():
            before = self._read_state()
            with self._planning_from(self._q_cmd):
                path: traj.JointPath | traj.Refusal | None = None
                for first in after:
                    path = self._plan(first, before)
                    if isinstance(path, traj.Refusal):
                        break
                    if path is not None:
                        self._q_cmd = path.waypoints[-1]
                else:
                    path = self._plan(action, before)
            refusal = path if isinstance(path, traj.Refusal) else None
            return ActionResult(
                ok=refusal is None,
                before=before,
                after=before,
                reason=None if refusal is None else refusal.reason,
                detail="" if refusal is None else refusal.detail,
                extra={} if refusal is None else refusal.extra(),
            )

    @contextlib.contextmanager
    def _planning_from(self, joints_deg: tuple[float, ...]) -> Iterator[None]:
        """Plan from ``joints_deg`` (where an earlier part of the motion ends) instead of the
        commanded joints, which are back as they were afterwards: planning moves nothing."""
        start = self._q_cmd
        self._q_cmd = joints_deg
        try:
            yield
        finally:
            self._q_cmd = start

    def _plan(
        self, action: RobotAction, before: RobotState
    ) -> traj.JointPath | traj.Refusal | None:
        """``action``'s checked path from the commanded joints (None: a gripper action)."""
        if action.kind in ("translate", "move_to"):
            path = self._plan_translation(action, before)
        elif action.kind == "rotate":
            path = self._plan_rotation(action)
        elif action.kind in ("open", "close"):
            return None
        else:
            return traj.Refusal("invalid", f"unknown action kind {action.kind!r}")
        if action.kind == "move_to" and isinstance(path, traj.JointPath):
            path = self._clear_of_objects(path, before.opening_m)
        return path

    def _clear_of_objects(
        self, path: traj.JointPath, opening_m: float
    ) -> traj.JointPath | traj.Refusal:
        """``path``, or ``object_collision`` if the gripper would touch an object on it.

        Asked of a ``move_to`` (the autonomous approach) only: the arm moves on its own, so it
        must not end inside an object or land a finger on one on the way. At every waypoint the
        fingers and the palm (``gripper_geometry.gripper_boxes``) must stay
        ``FINGERTIP_CLEARANCE_M`` (the margin the fingertips keep from the table) from every
        object's collision shapes; open fingers may end around an object, as a grasp does. A
        person's own commands may touch the object: that is how they grasp it.
        """
        for q in path.waypoints:
            boxes = gripper_boxes(q, opening_m)
            hit = self._bodies.object_near(boxes, traj.FINGERTIP_CLEARANCE_M)
            if hit is not None:
                return traj.Refusal("object_collision", f"the gripper would touch the {hit}")
        return path

    def _plan_translation(
        self, action: RobotAction, before: RobotState
    ) -> traj.JointPath | traj.Refusal:
        if action.kind == "move_to" and action.via_xyz is not None:
            if math.dist(before.tool_xyz, action.via_xyz) < 1e-4:  # already there: one line
                return self._plan_translation(replace(action, via_xyz=None), before)
            # Two lines, checked as one motion: to the point above, then down onto the target.
            # The line straight above the target keeps the pitch: the fingers go down (or, undone,
            # up) around the object without swinging; the other line turns it.
            rising = math.dist(before.tool_xyz[:2], action.via_xyz[:2]) < 1e-3
            to_via = replace(action, target_xyz=action.via_xyz, via_xyz=None,
                             pitch_deg=None if rising else action.pitch_deg)  # fmt: skip
            first = self._plan_translation(to_via, before)
            if isinstance(first, traj.Refusal):
                return first
            with self._planning_from(first.waypoints[-1]):
                at_via = replace(before, tool_xyz=action.via_xyz)
                second = self._plan_translation(replace(action, via_xyz=None), at_via)
            return second if isinstance(second, traj.Refusal) else traj.joined(first, second)
        if action.kind == "move_to":
            if action.target_xyz is None:
                return traj.Refusal("invalid", "move_to without a target")
            delta = tuple(t - c for t, c in zip(action.target_xyz, before.tool_xyz, strict=True))
        else:
            delta = tuple(action.delta_xyz)
        if not all(math.isfinite(d) for d in delta):
            return traj.Refusal("invalid", f"non-finite displacement {delta!r}")
        turn = 0.0 if action.pitch_deg is None else abs(action.pitch_deg - before.pitch_deg)
        if math.sqrt(sum(d * d for d in delta)) < 1e-5 and turn < 1e-3:
            return traj.Refusal("invalid", "zero displacement")
        return traj.plan_line(
            self._q_cmd,
            delta,  # type: ignore[arg-type]
            before.opening_m,
            linear_speed_m_s=self._linear_speed,
            joint_speeds_deg_s=self._joint_speeds,
            end_pitch_deg=action.pitch_deg if action.kind == "move_to" else None,
        )

    def _plan_rotation(self, action: RobotAction) -> traj.JointPath | traj.Refusal:
        if action.joint not in ("roll", "pitch"):
            return traj.Refusal(
                "invalid", f"rotate needs joint 'roll' or 'pitch', actually: {action.joint!r}"
            )
        if not math.isfinite(action.delta_deg) or abs(action.delta_deg) < 1e-6:
            return traj.Refusal("invalid", f"rotation of {action.delta_deg!r}°")
        index = 3 if action.joint == "pitch" else 4
        delta = kin.snap_to_limit(self._q_cmd[index], action.delta_deg, kin.JOINT_LIMITS_DEG[index])
        return traj.plan_joint(
            self._q_cmd,
            index,
            delta,
            self._bodies.opening_m(),
            linear_speed_m_s=self._linear_speed,
            joint_speeds_deg_s=self._joint_speeds,
        )

    def _grasp_check(self, after: RobotState) -> dict[str, object]:
        """Whether the closed fingers hold the target, and if not why (``grasp_check``)."""
        tips, _ = gripper_points(after.joints_deg, after.opening_m)
        tips_z = min(p[2] for p in tips)
        yaw = self._bodies.object_pose(self._target)[1]
        yaw_error = (yaw + 90.0 - jaw_yaw_deg(after.joints_deg) + 90.0) % 180.0 - 90.0
        # The object's top under the jaws: the slab of their footprint at the tips, and how far
        # below it the object is (a close over a spoon's handle is judged by the handle).
        slab = jaw_footprint(after.joints_deg, tips_z)
        within = tips_z + 0.01
        gap = self._bodies.gap_to(self._target, slab, within_m=within)
        return grasp_check(
            gripping=after.gripping == self._target,
            tips_z=tips_z,
            bounds=self._bodies.object_bounds(self._target),
            tool_xyz=after.tool_xyz,
            yaw_error_deg=yaw_error,
            top_z=None if gap >= within else tips_z - FOOTPRINT_THICKNESS_M - gap,
        )
