"""Issue 32: what the person vouched for becomes a take of their voice, through the real
dialogue, parser and PyBullet arm: a yes to "Did you say ...?", a command not taken back."""

from __future__ import annotations

import numpy as np
import pytest

from assistant.app import build_assistant
from assistant.config import Config
from assistant.dialogue.voice_takes import VoiceTakes
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.speech.types import Heard, Hypothesis, Transcript, Utterance
from assistant.speech.voice import FILE_NAME, VoiceMemory


@pytest.fixture(scope="module")
def arm():
    with PyBulletArm() as a:
        yield a


@pytest.fixture
def session(arm, tmp_path):
    assistant = build_assistant(
        Config.of(object_name="spoon", user="ana", learner="off", record=False,
                  users_dir=tmp_path / "u"),
        robot=arm,
    )  # fmt: skip
    memory = VoiceMemory(tmp_path / FILE_NAME)
    assistant.after_reply = VoiceTakes(memory)
    yield assistant, memory
    assistant.finish()


def _said(session, text: str, *, ask: bool = False, seed: int = 0):
    """``text`` as if spoken, with encoder frames of its own."""
    frames = np.random.default_rng(seed).normal(size=(6, 8)).astype(np.float32)
    transcript = Transcript(text, 0.7 if ask else 0.99, (Hypothesis(text, 0.7),), "whisper",
                            0.0, 0.0, features=frames)  # fmt: skip
    utterance = Utterance(np.zeros(1600, np.int16), 0.0, 0.1, "microphone")
    heard = Heard(utterance, transcript, session.parser.parse(text), 0, ask=ask)
    return session.handle_heard(heard)


def test_yes_to_did_you_say_keeps_the_take_of_what_was_asked_about(session, tmp_path):
    assistant, memory = session
    reply = _said(assistant, "move left", ask=True)
    assert "Did you say 'move left'?" in " ".join(reply.lines) and memory.summary() == {}
    assistant.handle_text("yes")  # typed: the answer counts, it is no take itself
    assert memory.summary() == {"move left": 1}
    assert VoiceMemory.load(tmp_path / FILE_NAME).summary() == {"move left": 1}


def test_no_to_did_you_say_keeps_nothing(session):
    assistant, memory = session
    _said(assistant, "move left", ask=True)
    _said(assistant, "no", seed=1)
    assert memory.summary() == {}


def test_a_command_is_kept_once_the_person_carries_on_and_not_if_they_take_it_back(session):
    assistant, memory = session
    _said(assistant, "move down")
    assert memory.summary() == {}  # not yet: the next input may undo it
    _said(assistant, "move right", seed=1)
    assert memory.summary() == {"move down": 1}
    assistant.handle_text("undo")
    assert memory.summary() == {"move down": 1}  # "move right" was taken back
    _said(assistant, "move up", seed=2)
    _said(assistant, "stop", seed=3)
    assert memory.summary() == {"move down": 1}  # neither a stopped command nor the stop
