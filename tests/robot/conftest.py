"""Shared fixtures of the arm tests: one headless simulated A255 reused across a module."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from assistant.robot.pybullet_arm import PyBulletArm


@pytest.fixture(scope="module")
def arm() -> Iterator[PyBulletArm]:
    with PyBulletArm() as a:
        yield a
