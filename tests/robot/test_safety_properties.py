"""Whatever a person says, in any order, the arm stays within its joint limits and off the table.

Random sequences of the primitives at every magnitude, executed as the dialogue executes them
(eq. 1 toward the object, then the arm's own checks); after each one the physics itself is asked
whether any part of the arm touches the table, and the measured joints are checked against the
A255's limits. A refused command must leave the arm where it was.
"""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from robot_helpers import say

from assistant.robot import kinematics as kin
from assistant.robot.pybullet_arm import PyBulletArm

PRIMITIVES = ("U", "D", "L", "R", "F", "B", "TU", "TD", "RL", "RR", "O", "C")
MAGNITUDES = ("s", "", "m", "a")
TABLE_CONTACT_M = -0.0005
"""Penetration the physics may report for a contact it resolves (half a millimetre)."""


@pytest.fixture(scope="module")
def arm():
    with PyBulletArm(seed=0) as a:
        yield a


_tokens = st.lists(
    st.tuples(st.sampled_from(PRIMITIVES), st.sampled_from(MAGNITUDES)).map(":".join),
    min_size=1,
    max_size=12,
)


@settings(
    max_examples=25,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(tokens=_tokens, name=st.sampled_from(("spoon", "key", "comb", "tweezers", "clip")))
def test_no_sequence_of_commands_leaves_the_limits_or_touches_the_table(arm, tokens, name):
    arm.reset(object_name=name)
    bodies = arm._bodies
    for token in tokens:
        before = arm.state()
        result = say(arm, token)
        after = arm.state()
        if not result.ok and result.duration_s == 0.0:
            assert after.joints_deg == before.joints_deg, (token, result.reason)
        assert kin.check_limits(after.joints_deg) is None, (tokens, token)
        touching = [  # the base stands on the table: every other link
            (c[3], c[8])
            for c in bodies.p.getClosestPoints(bodies.arm, bodies.table, 0.0)
            if c[3] >= 0 and c[8] < TABLE_CONTACT_M
        ]
        assert not touching, (tokens, token, touching)
