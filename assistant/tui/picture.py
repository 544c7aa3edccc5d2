"""The scene panel's two drawings: the table seen from above, and seen from behind the robot.

Both are orthographic projections of the same shapes (``geometry``) onto a braille ``Canvas``,
zoomed so the object and the fingertips fill the view: far away the whole arm shows, close up a
millimetre is a dot, so a person can see the fingers straddle a 12 mm handle. From above,
forward (away from the user) is up and the user's left is left; from behind, the user's left is
left and up is up — the way the user stands. The object's long axis is a dashed line and the
jaw's closing direction a bright line between the finger pads.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from rich.text import Text

from assistant.robot import kinematics as kin
from assistant.robot.types import Vec3
from assistant.robot.views import BASE_RADIUS_M, GripperView, ObjectView
from assistant.tui.canvas import Canvas, Point
from assistant.tui.canvas import convex_hull as _hull

DOT_SIZES_M: tuple[float, ...] = (0.001, 0.0015, 0.002, 0.003, 0.0045, 0.0065, 0.01, 0.015, 0.02)
"""The sizes of one braille dot a view zooms between (snapped, so it does not rescale at every
frame): 1 mm close up, 2 cm for the whole table."""
MARGIN_M = 0.02
"""Room left around the object and the fingertips."""
CLOSE_M = 0.06
"""Within this of the object's centre (horizontally) the views zoom onto the fingertips."""
CLOSE_VIEW_M = 0.07
"""How much a zoomed view shows around the fingertips: enough for the open jaws and a margin."""

LAYER_STYLES: tuple[str, ...] = (
    "#5f5f5f",  # 1 table edge, base
    "#87875f",  # 2 the other objects on the table (a finger can bump them too)
    "#a8a8a8",  # 3 arm and palm outline
    "bold #ffd75f",  # 4 object
    "#ff8700",  # 5 object's long axis (dashed, over the object)
    "bold #00d7d7",  # 6 fingers
    "bold #ff5fff",  # 7 jaw line (the closing direction)
    "bold #ffffff",  # 8 labels
)
TABLE, OTHER, ARM, OBJECT, AXIS, FINGER, JAW, LABEL = range(1, 9)


@dataclass(frozen=True, slots=True)
class _View:
    """A projection: world point → (u, v) metres on screen (u right, v up) and its box."""

    project: Callable[[Vec3], tuple[float, float]]
    centre: tuple[float, float]
    span_m: tuple[float, float]
    """What must show, across (u) and up (v), metres."""


def top_and_front(
    gripper: GripperView,
    obj: ObjectView,
    cols: int,
    rows: int,
    others: Sequence[ObjectView] = (),
) -> tuple[Text, Text]:
    """Both drawings for a ``cols`` × ``rows`` area: (from above, from behind), with the other
    objects on the table (``others``) dim where they fall in the view.

    The rows are shared between the views about 3:2 (the top view carries more).
    """
    top_rows = max(3, round(rows * 0.58))
    front_rows = max(2, rows - top_rows)
    top = _draw(_top_view(gripper, obj), gripper, obj, others, cols, top_rows, from_above=True)
    front = _draw(
        _front_view(gripper, obj), gripper, obj, others, cols, front_rows, from_above=False
    )
    return top, front


def _dot_size(span: tuple[float, float], width: int, height: int) -> float:
    need = max(span[0] / width, span[1] / height)
    for size in DOT_SIZES_M:
        if need <= size:
            return size
    return DOT_SIZES_M[-1]


def _top_view(gripper: GripperView, obj: ObjectView) -> _View:
    def project(p: Vec3) -> tuple[float, float]:
        return (-p[1], p[0])  # u = the user's right, v = forward

    tip = gripper.pose.xyz
    if _close(tip, obj):
        return _fit(project, [tip], CLOSE_VIEW_M - 2 * MARGIN_M)
    return _fit(project, [obj.xyz, tip], obj.length_m)


def _front_view(gripper: GripperView, obj: ObjectView) -> _View:
    def project(p: Vec3) -> tuple[float, float]:
        return (-p[1], p[2])  # u = the user's right, v = up

    tip = gripper.pose.xyz
    if _close(tip, obj):
        return _fit(project, [tip, (tip[0], tip[1], 0.0)], CLOSE_VIEW_M - 2 * MARGIN_M)
    return _fit(project, [obj.xyz, tip, (obj.xyz[0], obj.xyz[1], 0.0)], obj.length_m)


def _close(tip: Vec3, obj: ObjectView) -> bool:
    return math.hypot(tip[0] - obj.xyz[0], tip[1] - obj.xyz[1]) < CLOSE_M


def _fit(
    project: Callable[[Vec3], tuple[float, float]], keep: Sequence[Vec3], size: float
) -> _View:
    pts = [project(p) for p in keep]
    us = [p[0] for p in pts]
    vs = [p[1] for p in pts]
    span = (
        max(max(us) - min(us), size) + 2 * MARGIN_M,
        max(max(vs) - min(vs), size) + 2 * MARGIN_M,
    )
    centre = ((max(us) + min(us)) / 2, (max(vs) + min(vs)) / 2)
    return _View(project, centre, span)


def _draw(
    view: _View,
    gripper: GripperView,
    obj: ObjectView,
    others: Sequence[ObjectView],
    cols: int,
    rows: int,
    *,
    from_above: bool,
) -> Text:
    canvas = Canvas(cols, rows, LAYER_STYLES)
    # Dots are square: one scale for both axes. The centre sits on a grid of four dots, so
    # that small moves do not shift the whole picture.
    dot = _dot_size(view.span_m, canvas.width, canvas.height)
    scale = 1.0 / dot
    cu, cv = (round(c / (4 * dot)) * 4 * dot for c in view.centre)

    def to_dot(p: Vec3) -> Point:
        u, v = view.project(p)
        return (canvas.width / 2 + (u - cu) * scale, canvas.height / 2 - (v - cv) * scale)

    if from_above:
        _circle(canvas, to_dot((0.0, 0.0, 0.0)), BASE_RADIUS_M * scale, TABLE)
    else:
        left, right = to_dot((0.0, 1.0, 0.0)), to_dot((0.0, -1.0, 0.0))
        canvas.line(left, right, TABLE)

    def outlines(each: ObjectView) -> list[list[Point]]:
        return [[to_dot(c) for c in each.corners(box)] for box in each.boxes]

    target = outlines(obj)
    theirs = [(other, outlines(other)) for other in others]
    for _, boxes in theirs:  # the other objects first, under everything else
        for corners in boxes:
            canvas.fill_polygon(corners, OTHER)
    pose = gripper.pose
    canvas.line(to_dot((0.0, 0.0, kin.SHOULDER_HEIGHT_M)), to_dot(pose.elbow_xyz), ARM)
    canvas.line(to_dot(pose.elbow_xyz), to_dot(pose.wrist_xyz), ARM)
    canvas.line(to_dot(pose.wrist_xyz), to_dot(pose.xyz), ARM)
    for corners in target:
        canvas.fill_polygon(corners, OBJECT)
    yaw = math.radians(obj.yaw_deg)
    reach = obj.length_m * 0.7
    a = (obj.xyz[0] - reach * math.cos(yaw), obj.xyz[1] - reach * math.sin(yaw), obj.xyz[2])
    b = (obj.xyz[0] + reach * math.cos(yaw), obj.xyz[1] + reach * math.sin(yaw), obj.xyz[2])
    if from_above:
        canvas.line(to_dot(a), to_dot(b), AXIS, dashed=True)
    _outline(canvas, [to_dot(c) for c in gripper.palm_corners()], ARM)
    for finger in gripper.finger_corners():
        canvas.fill_polygon([to_dot(c) for c in finger], FINGER)
    left_pad, right_pad = gripper.pads()
    canvas.line(to_dot(left_pad), to_dot(right_pad), JAW)
    name = "from above" if from_above else "from behind"
    canvas.label((0, 0), f"{name}, {canvas.width / scale * 100:.0f} cm across", LABEL)
    if from_above:  # the object's name first: it has the first pick of the room
        _name(canvas, obj, target, OBJECT)
        for other, boxes in theirs:
            _name(canvas, other, boxes, OTHER)
    return canvas.to_text()


def _name(canvas: Canvas, obj: ObjectView, boxes: Sequence[Sequence[Point]], layer: int) -> None:
    """Write the object's name under it (over it when there is no room under it), if it is in
    view and the name would hide no finger: the person learns which shape is which object."""
    dots = [p for corners in boxes for p in corners]
    xs = [p[0] for p in dots]
    ys = [p[1] for p in dots]
    cx = (min(xs) + max(xs)) / 2
    if not (0 <= cx < canvas.width and max(ys) >= 0 and min(ys) < canvas.height):
        return
    x = cx - len(obj.name)  # a character is two dots wide
    if not canvas.label((x, max(ys) + 2), obj.name, layer, under=FINGER):
        canvas.label((x, min(ys) - 4), obj.name, layer, under=FINGER)


def _outline(canvas: Canvas, points: Sequence[Point], layer: int) -> None:
    """The outline of the convex hull of ``points`` (the palm: the object shows through it)."""
    hull = _hull(points)
    for a, b in zip(hull, hull[1:] + hull[:1], strict=True):
        canvas.line(a, b, layer)


def _circle(canvas: Canvas, centre: Point, radius: float, layer: int) -> None:
    n = 24
    pts = [
        (
            centre[0] + radius * math.cos(2 * math.pi * i / n),
            centre[1] + radius * math.sin(2 * math.pi * i / n),
        )
        for i in range(n + 1)
    ]
    for p, q in itertools.pairwise(pts):
        canvas.line(p, q, layer)
