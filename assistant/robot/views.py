"""The object's and the gripper's views from the simulator: the object URDF's boxes, its pose,
the fingers' and the palm's corners, and the table as last read (``TableView``).

Why its own module: the scene panel and the grasp guidance both need the real geometry (the
object URDF's boxes, the finger sizes of ``kinematics``), not a picture of it, and both must
work from a ``RobotState`` snapshot alone while the arm moves (the simulator is busy then).
The views are frozen values, and what is computed from them pure arithmetic.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from assistant.robot import kinematics as kin
from assistant.robot.types import RobotState, Vec3

BASE_RADIUS_M = 0.09
"""The A255's base cylinder (sim/README.md)."""
PALM_SIZE_M = (0.030, 0.090, 0.030)
"""The palm box along the tool axis, the jaw and the hand's side axis."""


@dataclass(frozen=True, slots=True)
class Box:
    """A box in its body's frame: centre, size (x, y, z) and pitch about the body's y axis."""

    centre: Vec3
    size: Vec3
    pitch_rad: float = 0.0


@dataclass(frozen=True, slots=True)
class ObjectView:
    """Where the object is now and what it is made of."""

    name: str
    xyz: Vec3
    """The geometric centre, world frame, metres."""
    yaw_deg: float
    """The long axis (the body's x) from +x, counter-clockwise seen from above."""
    boxes: tuple[Box, ...]

    @classmethod
    def of(cls, robot: Any, name: str, boxes: tuple[Box, ...]) -> ObjectView:
        """The object ``name`` as the arm reports it now (a robot without a yaw reports 0°)."""
        yaw_of = getattr(robot, "object_yaw_deg", None)
        yaw = float(yaw_of(name)) if yaw_of is not None else 0.0
        return cls(name=name, xyz=robot.object_position(name), yaw_deg=yaw, boxes=boxes)

    @property
    def length_m(self) -> float:
        return self.extent()[0]

    def extent(self) -> Vec3:
        """The bounding box's size in the object's own frame (length, width, height)."""
        lo = [math.inf] * 3
        hi = [-math.inf] * 3
        for box in self.boxes:
            for i in range(3):
                lo[i] = min(lo[i], box.centre[i] - box.size[i] / 2)
                hi[i] = max(hi[i], box.centre[i] + box.size[i] / 2)
        return (hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2])

    def to_local(self, xyz: Vec3) -> Vec3:
        """A world point in the object's frame (x along the long axis)."""
        c, s = math.cos(math.radians(self.yaw_deg)), math.sin(math.radians(self.yaw_deg))
        dx, dy, dz = (xyz[i] - self.xyz[i] for i in range(3))
        return (c * dx + s * dy, -s * dx + c * dy, dz)

    def corners(self, box: Box) -> list[Vec3]:
        """The eight corners of one of the object's boxes, world frame."""
        c, s = math.cos(math.radians(self.yaw_deg)), math.sin(math.radians(self.yaw_deg))
        cp, sp = math.cos(box.pitch_rad), math.sin(box.pitch_rad)
        out = []
        for ix in (-0.5, 0.5):
            for iy in (-0.5, 0.5):
                for iz in (-0.5, 0.5):
                    lx, ly, lz = ix * box.size[0], iy * box.size[1], iz * box.size[2]
                    # pitch about local y, then the box offset, then yaw about world z
                    px, pz = cp * lx + sp * lz, -sp * lx + cp * lz
                    bx, by, bz = px + box.centre[0], ly + box.centre[1], pz + box.centre[2]
                    out.append(
                        (
                            self.xyz[0] + c * bx - s * by,
                            self.xyz[1] + s * bx + c * by,
                            self.xyz[2] + bz,
                        )
                    )
        return out

    def top_at(self, local_x: float, local_y: float) -> float | None:
        """The object's top surface (world z) above a point of its own frame, or None if off it."""
        span = self.span_at(local_x, local_y)
        return None if span is None else span[1]

    def span_at(self, local_x: float, local_y: float) -> tuple[float, float] | None:
        """(bottom, top) world z of the object over a point of its own frame, or None if off it."""
        span: tuple[float, float] | None = None
        for box in self.boxes:
            hx, hy = box.size[0] / 2, box.size[1] / 2
            dx, dy = local_x - box.centre[0], local_y - box.centre[1]
            if abs(dx) <= hx and abs(dy) <= hy:
                mid = self.xyz[2] + box.centre[2] - math.sin(box.pitch_rad) * dx
                lo, hi = mid - box.size[2] / 2, mid + box.size[2] / 2
                span = (lo, hi) if span is None else (min(span[0], lo), max(span[1], hi))
        return span


@lru_cache(maxsize=16)
def urdf_boxes(urdf: Path) -> tuple[Box, ...]:
    """The collision boxes of a one-link object URDF (the shapes the simulator collides)."""
    root = ET.parse(urdf).getroot()
    boxes = []
    for collision in root.iter("collision"):
        geometry = collision.find("geometry/box")
        if geometry is None:
            continue
        size = tuple(float(v) for v in geometry.get("size", "0 0 0").split())
        origin = collision.find("origin")
        xyz = (0.0, 0.0, 0.0)
        pitch = 0.0
        if origin is not None:
            xyz = tuple(float(v) for v in origin.get("xyz", "0 0 0").split())  # type: ignore[assignment]
            pitch = float(origin.get("rpy", "0 0 0").split()[1])
        boxes.append(Box(centre=xyz, size=size, pitch_rad=pitch))  # type: ignore[arg-type]
    return tuple(boxes)


@lru_cache(maxsize=16)
def scene_boxes(name: str) -> tuple[Box, ...]:
    """An object's collision boxes, from the scene the arm loads (read once per object)."""
    from assistant.robot.scene import load_scene

    return urdf_boxes(load_scene().object(name).urdf)


def others_on_table(robot: Any, target: str) -> tuple[ObjectView, ...]:
    """The scene's other objects as the arm reports them now (none from an arm that does not
    name its objects): what a turn of the gripper must not push either."""
    names = getattr(robot, "object_names", None)
    if names is None:
        return ()
    return tuple(ObjectView.of(robot, n, scene_boxes(n)) for n in names() if n != target)


class TableView:
    """The target object and the others on the table, as last read from the simulator.

    Args:
        robot: the arm, which reports where the objects are.
        target: the object to grasp.
        boxes: the target's collision boxes (``urdf_boxes``).
    """

    def __init__(self, robot: Any, target: str, boxes: tuple[Box, ...]) -> None:
        self._robot = robot
        self._boxes = boxes
        self.target = ObjectView.of(robot, target, boxes)
        """The target as last read."""
        self.others = others_on_table(robot, target)
        """The other objects as last read."""
        self._tool_xyz = robot.state().tool_xyz
        """Where the tool was when the target was last read."""

    def target_at(self, state: RobotState, *, moving: bool) -> ObjectView:
        """The target for the arm's snapshot ``state``: read anew (with the others) when the arm
        is still, else the last one read, carried along with the gripper if it holds it (the
        simulator is busy during a move)."""
        name = self.target.name
        if not moving:
            self.others = others_on_table(self._robot, name)
            self.target = ObjectView.of(self._robot, name, self._boxes)
            self._tool_xyz = state.tool_xyz
            return self.target
        if state.holding == name:
            shift = [state.tool_xyz[i] - self._tool_xyz[i] for i in range(3)]
            xyz = tuple(self.target.xyz[i] + shift[i] for i in range(3))
            return ObjectView(name, xyz, self.target.yaw_deg, self._boxes)  # type: ignore[arg-type]
        return self.target


@dataclass(frozen=True, slots=True)
class GripperView:
    """The hand from a joint snapshot: the tool frame and the two fingers' corners."""

    pose: kin.ToolPose
    opening_m: float

    @classmethod
    def of(cls, state: RobotState) -> GripperView:
        return cls(kin.forward(state.joints_deg), state.opening_m)

    def finger_corners(self) -> tuple[list[Vec3], list[Vec3]]:
        """The left and the right finger's eight corners (pads face each other across the jaw)."""
        half = self.opening_m / 2 + kin.FINGER_THICKNESS_M / 2
        back = kin.FINGER_LENGTH_M / 2
        size = (kin.FINGER_LENGTH_M, kin.FINGER_THICKNESS_M, kin.FINGER_WIDTH_M)
        return (
            self._box_corners(self._offset(-back, half, 0.0), size),
            self._box_corners(self._offset(-back, -half, 0.0), size),
        )

    def palm_corners(self) -> list[Vec3]:
        centre = self._offset(-kin.FINGER_LENGTH_M - PALM_SIZE_M[0] / 2, 0.0, 0.0)
        return self._box_corners(centre, PALM_SIZE_M)

    def pads(self) -> tuple[Vec3, Vec3]:
        """The two pad centres (left, right): the closing direction runs between them."""
        half = self.opening_m / 2
        return (
            self._offset(-kin.FINGER_WIDTH_M / 2, half, 0.0),
            self._offset(-kin.FINGER_WIDTH_M / 2, -half, 0.0),
        )

    def _offset(self, along: float, jaw: float, side: float) -> Vec3:
        p = self.pose
        return tuple(  # type: ignore[return-value]
            p.xyz[i] + along * p.axis[i] + jaw * p.jaw[i] + side * p.side[i] for i in range(3)
        )

    def _box_corners(self, centre: Vec3, size: Vec3) -> list[Vec3]:
        p = self.pose
        out = []
        for a in (-0.5, 0.5):
            for j in (-0.5, 0.5):
                for s in (-0.5, 0.5):
                    out.append(
                        tuple(
                            centre[i]
                            + a * size[0] * p.axis[i]
                            + j * size[1] * p.jaw[i]
                            + s * size[2] * p.side[i]
                            for i in range(3)
                        )
                    )
        return out  # type: ignore[return-value]
