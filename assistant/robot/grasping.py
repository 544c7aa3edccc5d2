"""The bodies in the simulator and the gripper's physics: load, command, read, judge a grasp.

Why separate from ``pybullet_arm``: this is the one place that knows PyBullet body and link ids,
contact parameters and the physical grasp test, so the arm module can stay about motion. The
grasp is pure physics — friction between high-friction pads and the object under a limited finger
force; nothing welds the object to the gripper.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from assistant.robot import kinematics as kin
from assistant.robot.scene import Scene
from assistant.robot.types import GraspStatus, Vec3

if TYPE_CHECKING:
    from assistant.robot.gripper_geometry import Box

_LOGGER = logging.getLogger(__name__)

ARM_JOINTS: tuple[str, ...] = ("j1", "j2", "j3", "j4", "j5")
FINGER_JOINTS: tuple[str, ...] = ("finger_left_joint", "finger_right_joint")
LIFT_SUCCESS_M = 0.01
"""An object held by both pads whose centre rose this much is grasped."""
ARM_FORCES_N_M: tuple[float, ...] = (200.0, 200.0, 120.0, 40.0, 10.0)
"""Motor torque limits of J1..J5 in the simulator."""
ARM_POSITION_GAIN = 0.3
ARM_VELOCITY_GAIN = 1.0


@dataclass(frozen=True, slots=True)
class GripperConfig:
    """The servo gripper and contact parameters (tuned so thin objects can be pinched)."""

    force_n: float = 2.0
    """Each finger's force limit, newtons."""
    speed_m_s: float = 0.06
    """Each finger's closing speed."""
    pad_friction: float = 1.5
    object_friction: float = 1.0
    table_friction: float = 0.5
    spinning_friction: float = 0.002
    max_time_s: float = 0.8
    """A close or open gives up waiting after this long (simulated)."""
    still_speed_m_s: float = 0.002
    still_steps: int = 6
    min_steps: int = 6


@dataclass
class ArmBodies:
    """Ids of the table, the arm and the objects in one simulator, with their accessors."""

    p: Any
    arm: int
    table: int
    objects: dict[str, int]
    arm_idx: tuple[int, ...]
    finger_idx: tuple[int, ...]
    finger_links: tuple[int, ...]
    gripper: GripperConfig
    rest_z: dict[str, float]
    _box_shapes: dict[tuple[float, ...], int] = field(default_factory=dict, repr=False)
    """Collision shapes of the query boxes (``trajectory.gripper_boxes``, the jaws' footprint)
    by half extents, made once for the queries of ``object_near`` and ``gap_to``."""

    @classmethod
    def load(
        cls,
        p: Any,
        scene: Scene,
        starts: list[tuple[Vec3, float]],
        gripper: GripperConfig,
    ) -> ArmBodies:
        """Load everything into a freshly reset simulator, objects at ``starts`` (xyz, yaw)."""
        table = p.loadURDF(str(scene.table_urdf), useFixedBase=True)
        arm = p.loadURDF(str(scene.robot_urdf), (0, 0, 0), useFixedBase=True)
        names = {p.getJointInfo(arm, i)[1].decode(): i for i in range(p.getNumJoints(arm))}
        missing = [n for n in ARM_JOINTS + FINGER_JOINTS if n not in names]
        if missing:
            from assistant.errors import SimulationError

            raise SimulationError(f"{scene.robot_urdf} lacks the joints {missing}")
        arm_idx = tuple(names[n] for n in ARM_JOINTS)
        finger_idx = tuple(names[n] for n in FINGER_JOINTS)
        objects = {}
        for obj, (xyz, yaw) in zip(scene.objects, starts, strict=True):
            quat = p.getQuaternionFromEuler((0.0, 0.0, math.radians(yaw)))
            objects[obj.name] = p.loadURDF(str(obj.urdf), xyz, quat)
        bodies = cls(p, arm, table, objects, arm_idx, finger_idx, finger_idx, gripper, {})
        bodies._tune()
        return bodies

    def _tune(self) -> None:
        p, g = self.p, self.gripper
        p.changeDynamics(self.table, -1, lateralFriction=g.table_friction)
        for link in self.finger_links:
            p.changeDynamics(
                self.arm,
                link,
                lateralFriction=g.pad_friction,
                spinningFriction=g.spinning_friction,
                frictionAnchor=True,
            )
        for body in self.objects.values():
            # Sleeping lets an object at rest drop out of the solver (a 5x faster step); any
            # contact with the moving gripper wakes it, so the physics is unchanged.
            p.changeDynamics(
                body,
                -1,
                lateralFriction=g.object_friction,
                spinningFriction=g.spinning_friction,
                frictionAnchor=True,
                activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING,
            )
        # Joints without a motor command would otherwise be held by PyBullet's default
        # velocity motor; every joint gets an explicit command in set_arm.

    def set_arm(self, joints_deg: tuple[float, ...], finger_each_m: float) -> None:
        """Teleport the arm (reset only) and aim its motors there."""
        q = kin.crs_to_urdf(joints_deg)
        for idx, value in zip(self.arm_idx, q, strict=True):
            self.p.resetJointState(self.arm, idx, value)
        for idx in self.finger_idx:
            self.p.resetJointState(self.arm, idx, finger_each_m)
        self.command_arm(joints_deg)
        self.command_fingers(finger_each_m)

    def command_arm(self, joints_deg: tuple[float, ...]) -> None:
        self._motors(
            self.arm,
            self.arm_idx,
            self._position_control,
            targetPositions=kin.crs_to_urdf(joints_deg),
            forces=ARM_FORCES_N_M,
            positionGains=self._gains[0],
            velocityGains=self._gains[1],
        )

    def command_fingers(self, each_m: float) -> None:
        g = self.gripper
        for idx in self.finger_idx:
            self.p.setJointMotorControl2(
                self.arm,
                idx,
                self.p.POSITION_CONTROL,
                targetPosition=each_m,
                force=g.force_n,
                maxVelocity=g.speed_m_s,
            )

    def __post_init__(self) -> None:
        # The BulletClient builds a new partial on every attribute access; the per-step calls
        # are bound once here (a third of the stepping loop's overhead otherwise).
        self._step = self.p.stepSimulation
        self._joint_states = self.p.getJointStates
        self._contacts = self.p.getContactPoints
        self._motors = self.p.setJointMotorControlArray
        self._position_control = self.p.POSITION_CONTROL
        self._gains = ((ARM_POSITION_GAIN,) * 5, (ARM_VELOCITY_GAIN,) * 5)

    def step(self) -> None:
        self._step()

    def arm_joints_deg(self) -> tuple[float, ...]:
        states = self._joint_states(self.arm, self.arm_idx)
        return kin.urdf_to_crs([s[0] for s in states])

    def finger_positions(self) -> tuple[float, ...]:
        return tuple(s[0] for s in self.p.getJointStates(self.arm, self.finger_idx))

    def finger_speeds(self) -> tuple[float, ...]:
        return tuple(s[1] for s in self.p.getJointStates(self.arm, self.finger_idx))

    def opening_m(self) -> float:
        """The gap between the pads: each finger's inner face is at its joint value."""
        return max(0.0, sum(self.finger_positions()))

    def object_pose(self, name: str) -> tuple[Vec3, float]:
        """(geometric centre, yaw of the long axis in degrees) of one object."""
        body = self._body(name)
        xyz, quat = self.p.getBasePositionAndOrientation(body)
        m = self.p.getMatrixFromQuaternion(quat)
        yaw = math.degrees(math.atan2(m[3], m[0]))
        return (tuple(xyz), kin.wrap_deg(yaw))  # type: ignore[return-value]

    def record_rest(self) -> None:
        """Remember each object's resting height (the reference of "lifted"), and let it sleep."""
        self.rest_z = {n: self.object_pose(n)[0][2] for n in self.objects}
        for body in self.objects.values():
            self.p.changeDynamics(body, -1, activationState=self.p.ACTIVATION_STATE_SLEEP)

    def touched_by_both(self) -> set[int]:
        """Bodies that both finger pads touch now."""
        left, right = (
            {c[2] for c in self._contacts(bodyA=self.arm, linkIndexA=link)}
            for link in self.finger_links
        )
        return left & right

    def push_force_n(self) -> float:
        """The largest net force the arm exerts on any one object (or the table), newtons.

        A grasp's squeeze cancels out in the net force; pressing an object into the table does
        not, which is how a physically blocked motion is told from a held object.
        """
        net: dict[int, list[float]] = {}
        for c in self._contacts(bodyA=self.arm):
            n, f = c[7], c[9]
            acc = net.setdefault(c[2], [0.0, 0.0, 0.0])
            acc[0] += n[0] * f
            acc[1] += n[1] * f
            acc[2] += n[2] * f
        return max((math.sqrt(x * x + y * y + z * z) for x, y, z in net.values()), default=0.0)

    def object_near(self, boxes: Sequence[Box], clearance_m: float) -> str | None:
        """The first object (by name) that one of ``boxes`` comes within ``clearance_m`` of
        (or cuts into), or None.

        A query of the physics' own collision shapes (the objects' compound boxes) against
        shapes placed where the boxes are: nothing in the simulation moves or changes.
        """
        for box in boxes:
            for name, body in self.objects.items():
                if self._distance(body, box, clearance_m) < clearance_m:
                    return name
        return None

    def gap_to(self, name: str, box: Box, within_m: float) -> float:
        """How far one object is from ``box`` (0 when they touch or cut), at most ``within_m``.

        The same query of the collision shapes as :meth:`object_near`.
        """
        return self._distance(self._body(name), box, within_m)

    def _distance(self, body: int, box: Box, within_m: float) -> float:
        centre, quat, half = box
        key = tuple(round(v, 6) for v in half)
        shape = self._box_shapes.get(key)
        if shape is None:
            shape = self.p.createCollisionShape(self.p.GEOM_BOX, halfExtents=list(half))
            self._box_shapes[key] = shape
        hits = self.p.getClosestPoints(
            bodyA=body,
            bodyB=-1,
            distance=within_m,
            collisionShapeB=shape,
            collisionShapePositionB=list(centre),
            collisionShapeOrientationB=list(quat),
        )
        return max(0.0, min((h[8] for h in hits), default=within_m))

    def object_bounds(self, name: str) -> tuple[Vec3, Vec3]:
        """An object's axis-aligned bounding box now: (lowest corner, highest corner), metres."""
        low, high = self.p.getAABB(self._body(name))
        return (tuple(low), tuple(high))  # type: ignore[return-value]

    def _body(self, name: str) -> int:
        try:
            return self.objects[name]
        except KeyError:
            raise ValueError(
                f"no object {name!r} in the scene; expected one of {tuple(self.objects)}"
            ) from None


def grasp_status_of(bodies: ArmBodies, target: str | None) -> GraspStatus:
    """Judge the grasp of ``target``, or (None) of whichever object both pads touch."""
    both = bodies.touched_by_both()
    if target is None:
        names = [n for n, body in bodies.objects.items() if body in both]
        if not names:
            return GraspStatus(None, False, 0.0, False)
    else:
        names = [target]
    best: GraspStatus | None = None
    for name in names:
        touched = bodies.objects[name] in both if name in bodies.objects else False
        lifted = bodies.object_pose(name)[0][2] - bodies.rest_z.get(name, 0.0)
        status = GraspStatus(name, touched, lifted, touched and lifted >= LIFT_SUCCESS_M)
        if best is None or status.success:
            best = status
    assert best is not None
    return best


def jaw_yaw_deg(joints_deg: tuple[float, ...]) -> float:
    """The jaw line's direction seen from above, degrees in [−90, 90) (a line has no sign)."""
    jaw = kin.forward(joints_deg).jaw
    yaw = math.degrees(math.atan2(jaw[1], jaw[0]))
    return (yaw + 90.0) % 180.0 - 90.0


ALONG_AXIS_DEG = 45.0
"""Jaws within this of an object's long axis close along it, not across it."""
ABOVE_M = 0.0005
"""Fingertips this far above the object's top under the jaws closed over it, not on it (the
grasp guidance's height tolerance: the arm's moves are not finer)."""
BESIDE_M = 0.008
"""A tool centre this far outside an object's outline seen from above closed beside it."""


def grasp_check(
    *,
    gripping: bool,
    tips_z: float,
    bounds: tuple[Vec3, Vec3],
    tool_xyz: Vec3,
    yaw_error_deg: float,
    top_z: float | None = None,
) -> dict[str, object]:
    """After a close: is the object between the pads, and if not, the likeliest reason.

    Args:
        gripping: both finger pads touch the object.
        tips_z: the lowest fingertip corner, metres.
        bounds: the object's bounding box now (lowest corner, highest corner).
        tool_xyz: the tool centre point.
        yaw_error_deg: how far to roll so the jaw crosses the object's long axis
            (``PyBulletArm.grasp_yaw_error_deg``; positive = rotate left).
        top_z: the object's top under the jaws (a spoon's handle is lower than its bowl);
            None: the top of its bounding box.

    Returns ``{"held": bool, "miss": code | None, "by": number | None, "toward": primitive |
    None}``: ``miss`` is ``beside`` (the tool centre was ``by`` metres off the object seen from
    above; ``toward`` the way to it in the user's words), ``along`` (the jaws were ``by``
    degrees off crossing its long axis; ``toward`` the roll that fixes it), ``above`` (the
    fingertips closed ``by`` metres over its top) or ``slipped`` (it was there and got away).

    >>> box = ((0.24, 0.16, 0.0), (0.26, 0.18, 0.008))
    >>> grasp_check(gripping=False, tips_z=0.03, bounds=box, tool_xyz=(0.25, 0.17, 0.03),
    ...             yaw_error_deg=0.0)["miss"]
    'above'
    >>> grasp_check(gripping=False, tips_z=0.005, bounds=box, tool_xyz=(0.25, 0.0, 0.005),
    ...             yaw_error_deg=0.0)["toward"]
    'L'
    >>> grasp_check(gripping=False, tips_z=0.006, bounds=box, tool_xyz=(0.25, 0.17, 0.006),
    ...             yaw_error_deg=0.0, top_z=0.002)["by"]  # over a part lower than the top
    0.004
    """
    if gripping:
        return {"held": True, "miss": None, "by": None, "toward": None}
    (x0, y0, _), (x1, y1, box_top) = bounds
    top_z = box_top if top_z is None else top_z
    x, y = tool_xyz[0], tool_xyz[1]
    ox = (x0 - x) if x < x0 else (x1 - x) if x > x1 else 0.0  # from the tool to the object
    oy = (y0 - y) if y < y0 else (y1 - y) if y > y1 else 0.0
    off = math.hypot(ox, oy)
    if off > BESIDE_M:
        toward = ("F" if ox > 0 else "B") if abs(ox) >= abs(oy) else ("L" if oy > 0 else "R")
        return {"held": False, "miss": "beside", "by": round(off, 4), "toward": toward}
    if abs(yaw_error_deg) > ALONG_AXIS_DEG:
        roll = "RL" if yaw_error_deg > 0 else "RR"
        return {"held": False, "miss": "along", "by": round(abs(yaw_error_deg), 1), "toward": roll}
    if tips_z - top_z > ABOVE_M:
        return {"held": False, "miss": "above", "by": round(tips_z - top_z, 4), "toward": "D"}
    return {"held": False, "miss": "slipped", "by": None, "toward": None}
