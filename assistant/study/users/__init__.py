"""Simulated users: seeded policies that watch the arm and say the grammar's commands.

``assistant.study.corpus.make_user`` builds one from the corpus seed;
``SimulatedUser.next_command(view)`` is the closed loop and ``session.run_session`` runs it against
an arm. Habits and group parameters live in ``habits``, perception in ``perception``, the choice of
axis and magnitude word in ``choice``, phrasing in ``voice``, the session drivers in ``session``.
"""

from __future__ import annotations

from assistant.study.users.habits import (
    GROUP_PARAMS,
    GROUPS,
    GroupParams,
    GroupPrototype,
    Habits,
    after_practice,
    sample_habits,
    sample_prototype,
)
from assistant.study.users.perception import Percept, View, perceive
from assistant.study.users.policy import SimulatedUser
from assistant.study.users.voice import Utterance, Voice

__all__ = [
    "GROUPS",
    "GROUP_PARAMS",
    "GroupParams",
    "GroupPrototype",
    "Habits",
    "Percept",
    "SimulatedUser",
    "Utterance",
    "View",
    "Voice",
    "after_practice",
    "perceive",
    "sample_habits",
    "sample_prototype",
]
