"""Read ``sim/scene.toml``: where the table, the arm and the five objects are.

The scene is data so that a study can move an object without touching code; this module only
parses and validates it into frozen values (the simulator never reads files itself).
"""

from __future__ import annotations

import logging
import tomllib
from dataclasses import dataclass
from pathlib import Path

from assistant.errors import ConfigError
from assistant.paths import SIM_DIR
from assistant.robot.types import Vec3

_LOGGER = logging.getLogger(__name__)

DEFAULT_SCENE = SIM_DIR / "scene.toml"


@dataclass(frozen=True, slots=True)
class SceneObject:
    """One graspable object at its fixed starting pose."""

    name: str
    urdf: Path
    xyz: Vec3
    """The geometric centre at rest on the table, metres, world frame."""
    yaw_deg: float
    """The long axis from +x, counter-clockwise seen from above, degrees."""


@dataclass(frozen=True, slots=True)
class Scene:
    """The work cell."""

    table_urdf: Path
    robot_urdf: Path
    home_tool_xyz: Vec3
    home_pitch_deg: float
    home_roll_deg: float
    objects: tuple[SceneObject, ...]

    def object(self, name: str) -> SceneObject:
        """The object called ``name``; ``ValueError`` listing the names if there is none."""
        for obj in self.objects:
            if obj.name == name:
                return obj
        raise ValueError(f"no object {name!r} in the scene; expected one of {self.names()}")

    def names(self) -> tuple[str, ...]:
        return tuple(o.name for o in self.objects)


def _vec3(value: object, key: str) -> Vec3:
    if not (isinstance(value, list) and len(value) == 3):
        raise ConfigError(f"expected a list of three numbers, actually: {value!r}", key)
    try:
        x, y, z = (float(v) for v in value)
    except (TypeError, ValueError) as e:
        raise ConfigError(f"expected numbers, actually: {value!r}", key) from e
    return (x, y, z)


def _path(base: Path, value: object, key: str) -> Path:
    if not isinstance(value, str):
        raise ConfigError(f"expected a file name, actually: {value!r}", key)
    path = (base / value).resolve()
    if not path.is_file():
        raise ConfigError(f"no such file {str(path)!r}", key)
    return path


def load_scene(path: Path | None = None) -> Scene:
    """Parse a scene file (default ``sim/scene.toml``); URDF paths are relative to it.

    Raises:
        ConfigError: a missing file, key or URDF, or a malformed value (names the key).
    """
    path = DEFAULT_SCENE if path is None else Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise ConfigError(f"cannot read the scene file {str(path)!r}: {e.strerror}") from e
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{path}: not valid TOML: {e}") from e
    base = path.parent
    try:
        robot = data["robot"]
        objects = []
        for i, item in enumerate(data["objects"]):
            key = f"objects[{i}]"
            objects.append(
                SceneObject(
                    name=str(item["name"]),
                    urdf=_path(base, item["urdf"], f"{key}.urdf"),
                    xyz=_vec3(item["xyz"], f"{key}.xyz"),
                    yaw_deg=float(item.get("yaw_deg", 0.0)),
                )
            )
        scene = Scene(
            table_urdf=_path(base, data["table"]["urdf"], "table.urdf"),
            robot_urdf=_path(base, robot["urdf"], "robot.urdf"),
            home_tool_xyz=_vec3(robot["home_tool_xyz"], "robot.home_tool_xyz"),
            home_pitch_deg=float(robot["home_pitch_deg"]),
            home_roll_deg=float(robot.get("home_roll_deg", 0.0)),
            objects=tuple(objects),
        )
    except KeyError as e:
        raise ConfigError(f"{path}: missing key", str(e.args[0])) from e
    if len(set(scene.names())) != len(scene.objects) or not scene.objects:
        raise ConfigError(f"{path}: object names must be unique and non-empty: {scene.names()}")
    return scene
