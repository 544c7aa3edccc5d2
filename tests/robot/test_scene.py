"""The scene file: five objects within reach, apart, at documented poses; bad files are named."""

from __future__ import annotations

from pathlib import Path

import pytest

from assistant.errors import ConfigError
from assistant.robot import kinematics as kin
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.scene import DEFAULT_SCENE, load_scene
from assistant.robot.types import RobotAction


def test_the_five_objects_of_the_paper() -> None:
    scene = load_scene()
    assert scene.names() == ("comb", "spoon", "tweezers", "key", "clip")


def test_objects_rest_where_the_scene_says_and_do_not_touch(arm: PyBulletArm) -> None:
    arm.reset()
    scene = load_scene()
    p, bodies = arm._p, arm._bodies
    for obj in scene.objects:
        assert arm.object_position(obj.name) == pytest.approx(obj.xyz, abs=0.0005)
        assert arm.object_yaw_deg(obj.name) == pytest.approx(obj.yaw_deg, abs=0.5)
    names = list(bodies.objects)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            gap = min(c[8] for c in p.getClosestPoints(bodies.objects[a], bodies.objects[b], 1.0))
            assert gap > 0.02, (a, b, gap)


def test_every_object_is_reachable_pointing_down_with_the_jaw_across_it() -> None:
    for obj in load_scene().objects:
        x, y, z = obj.xyz
        sol = kin.inverse((x, y, z), -90.0, 0.0)
        assert sol.ok, (obj.name, sol.reason, sol.detail)


def test_most_objects_need_a_rotation_from_home(arm: PyBulletArm) -> None:
    """The paper's users had an orient stage: the home jaw is not lined up with the objects."""
    arm.reset()
    assert arm.execute(RobotAction("rotate", joint="pitch", delta_deg=-45.0)).ok
    errors = [abs(arm.grasp_yaw_error_deg(n)) for n in arm.object_names()]
    assert sum(e > 10.0 for e in errors) >= 4


def test_bad_scene_files_name_the_problem(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read"):
        load_scene(tmp_path / "missing.toml")
    bad = tmp_path / "scene.toml"
    sim = DEFAULT_SCENE.parent
    text = (
        DEFAULT_SCENE.read_text()
        .replace('"objects/', f'"{sim}/objects/')
        .replace('"a255.urdf"', f'"{sim}/a255.urdf"')
    )
    bad.write_text(text.replace('"table.urdf"', '"nope.urdf"'))
    with pytest.raises(ConfigError, match=r"^table\.urdf: no such file .*nope\.urdf"):
        load_scene(bad)
    bad.write_text(text.replace("[robot]", "[robt]"))
    with pytest.raises(ConfigError, match="missing key"):
        load_scene(bad)
    bad.write_text("not toml [")
    with pytest.raises(ConfigError, match="TOML"):
        load_scene(bad)
