"""Issue 32 end to end on one real person: a word Whisper mishears is asked about once their
takes can tell it, a yes keeps the take, and with voice learning off nothing changes."""

from __future__ import annotations

import pytest

from assistant import paths
from assistant.app import build_assistant, session_pipeline
from assistant.config import Config, SpeechConfig
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.speech.voice import FILE_NAME, VoiceMemory

PERSON = paths.FIXTURES_DIR / "real" / "one-person"
THREE = PERSON / "three" / "audio_05-08-23-24-49-484jd1m8m3l.wav"
THREE_AS_SORRY = PERSON / "three" / "audio_05-08-23-25-14-3296lqr7zhk.wav"
"""Whisper alone hears this take as "sorry"."""
TWO = PERSON / "two" / "audio_05-08-23-04-59-800nes7p9__.wav"


@pytest.fixture
def session(tmp_path):
    with PyBulletArm() as arm:
        assistant = build_assistant(
            Config.of(object_name="spoon", user="feiyu", learner="off", record=False,
                      users_dir=tmp_path),
            robot=arm,
        )  # fmt: skip
        for word, command in (("three", "move up"), ("two", "move right")):
            assistant.phrasebook.teach(word, command, assistant.parser)
        yield assistant
        assistant.finish()


def _hear(pipeline, path):
    (heard,) = pipeline.hear_file(path)
    return heard


def test_the_persons_takes_turn_a_mishearing_into_a_question_and_yes_keeps_it(session, tmp_path):
    off = session_pipeline(session, SpeechConfig(engine="whisper", voice_learning=False))
    with off:
        assert _hear(off, THREE_AS_SORRY).parse.kind == "rejected"
    assert session.after_reply is None
    with session_pipeline(session, SpeechConfig(engine="whisper")) as pipeline:
        assert _hear(pipeline, THREE_AS_SORRY).parse.kind == "rejected"  # no takes yet
        for take in (THREE, TWO):
            heard = _hear(pipeline, take)
            assert heard.parse.kind == "command" and not heard.ask
            assert session.handle_heard(heard).results
        session.handle_text("move down")  # carried on: neither was taken back
        assert pipeline.voice.summary() == {"three": 1, "two": 1}

        heard = _hear(pipeline, THREE_AS_SORRY)
        assert heard.ask and heard.parse.text == "three"
        reply = session.handle_heard(heard)
        assert "Did you say 'three'?" in " ".join(reply.lines) and not reply.results
        up = session.robot.state().tool_xyz[2]
        assert session.handle_text("yes").results
        assert session.robot.state().tool_xyz[2] > up + 0.01
    assert VoiceMemory.load(tmp_path / "feiyu" / FILE_NAME).summary() == {"three": 2, "two": 1}
