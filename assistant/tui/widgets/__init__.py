"""The app's panels, one widget per module."""

from __future__ import annotations

from assistant.tui.widgets.arm import ArmPanel
from assistant.tui.widgets.learner import LearnerPanel
from assistant.tui.widgets.scene import ScenePanel
from assistant.tui.widgets.transcript import Transcript
from assistant.tui.widgets.voice import VoicePanel

__all__ = ["ArmPanel", "LearnerPanel", "ScenePanel", "Transcript", "VoicePanel"]
