"""Settings in one place (issue 31): the enums name every value the rest of the code takes."""

from __future__ import annotations

import pytest

from assistant.config import Config, LearnerMode, LearnerSettings, Motion, object_names
from assistant.learning.intent import MODES, SETTINGS
from assistant.robot.motion import MOTION_MODES
from assistant.robot.scene import load_scene


def test_the_enums_are_the_values_the_parts_take():
    assert {s.value for s in LearnerSettings} == set(SETTINGS)
    assert {m.value for m in LearnerMode} - {"off"} == set(MODES)
    assert {m.value for m in Motion} == set(MOTION_MODES)
    assert object_names() == load_scene().names()


def test_a_config_from_flat_keywords_checks_names_and_values():
    c = Config.of(object_name="key", learner="online", learner_settings="paper", users_dir="u")
    assert c.learner.mode is LearnerMode.ONLINE and c.learner.settings is LearnerSettings.PAPER
    assert str(c.storage.users_dir) == "u" and c.session.object_name == "key"
    with pytest.raises(TypeError, match="no such setting"):
        Config.of(colour="blue")
    with pytest.raises(ValueError, match="expected motion from toward, paper"):
        Config.of(motion="sideways")
