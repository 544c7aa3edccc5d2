"""The robot modules' doctests (eq. 1 examples, IK examples) run with the suite."""

from __future__ import annotations

import doctest

import pytest

from assistant.robot import kinematics, motion


@pytest.mark.parametrize("module", [kinematics, motion])
def test_doctests(module: object) -> None:
    failures, tried = doctest.testmod(module)  # type: ignore[arg-type]
    assert tried > 0 and failures == 0
