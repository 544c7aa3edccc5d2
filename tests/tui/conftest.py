"""Fixtures of the terminal-UI tests: a real session (PyBullet arm, parser, learner) in the app."""

from __future__ import annotations

from pathlib import Path

import pytest

from assistant.app import build_assistant
from assistant.config import Config
from assistant.robot.pybullet_arm import DEFAULT_JOINT_SPEED_SCALE, PyBulletArm
from assistant.robot.scene import load_scene
from assistant.tui.app import GraspApp

SLOW_M_S = 0.05
"""Tool speed of the tests' real-time arm."""


def make_app(
    tmp_path: Path | None = None,
    *,
    object_name: str = "spoon",
    learner: str = "off",
    learner_settings: str = "paper",
    realtime: bool = False,
    speed_m_s: float = SLOW_M_S,
    joint_speed_scale: float = DEFAULT_JOINT_SPEED_SCALE,
    voice=None,
    no_microphone: str | None = None,
    speaker=None,
) -> GraspApp:
    """The app around a fresh session; logged under ``tmp_path`` when given.

    ``realtime`` paces the arm to the wall clock at a third of its usual tool speed, so that
    a move lasts long enough (seconds) for a test to stop it midway on a loaded machine.
    """
    robot = None
    if realtime:
        robot = PyBulletArm(seed=0, realtime=True, linear_speed_m_s=speed_m_s,
                            joint_speed_scale=joint_speed_scale)  # fmt: skip
    assistant = build_assistant(
        Config.of(
            object_name=object_name,
            seed=0,
            learner=learner,
            learner_settings=learner_settings,
            record=tmp_path is not None,
            sessions_dir=tmp_path,
            users_dir=tmp_path,
        ),
        robot=robot,
    )
    return GraspApp(
        assistant,
        object_name=object_name,
        object_urdf=load_scene().object(object_name).urdf,
        learner_mode=learner,
        voice=voice,
        no_microphone=no_microphone,
        speaker=speaker,
    )


@pytest.fixture
def app_factory(tmp_path: Path):
    made: list[GraspApp] = []

    def make(**kwargs) -> GraspApp:
        app = make_app(tmp_path, **kwargs)
        made.append(app)
        return app

    yield make
    for app in made:
        if app.assistant is not None:
            app.assistant.finish("quit")
            app.assistant.robot.close()
