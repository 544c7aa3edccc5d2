"""The voice panel and spoken commands in the app, from a committed recording played in real
time through the microphone path (``run --speech FILE``) and recognised by PocketSphinx."""

from __future__ import annotations

import argparse
import asyncio
import time
from functools import partial
from pathlib import Path

import pytest

from assistant import paths
from assistant.app import session_pipeline
from assistant.config import SpeechConfig
from assistant.dialogue.screen_words import render_app
from assistant.errors import AudioUnavailable
from assistant.speech.microphone import InputDevice
from assistant.tui import cli as run_cli
from assistant.tui.voice_feed import NO_SPEECH, VoiceFeed
from assistant.tui.widgets import Transcript, VoicePanel

MOVE_DOWN = paths.FIXTURES_DIR / "cmd-011-tune-clean.flac"
"""A person saying "move down a little" (recordings/fixtures/manifest.json)."""


class NotedVoicePanel(VoicePanel):
    """The voice panel, noting every state it showed and the loudest level it was given."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.states: list[str] = [self.state]
        self.loudest_db = -100.0

    def watch_state(self, state: str) -> None:
        self.states.append(state)

    def watch_level_db(self, db: float) -> None:
        super().watch_level_db(db)
        self.loudest_db = max(self.loudest_db, db)


@pytest.fixture
def noted_voice(monkeypatch) -> None:
    """The app's voice panel is a ``NotedVoicePanel``."""
    monkeypatch.setattr("assistant.tui.app.VoicePanel", NotedVoicePanel)


def feed(path: Path):
    speech = SpeechConfig(engine="pocketsphinx")
    return lambda assistant: VoiceFeed(str(path), partial(session_pipeline, assistant, speech))


async def until(pilot, condition, timeout: float = 30.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        await pilot.pause(0.05)


def test_a_spoken_command_is_heard_shown_and_carried_out(app_factory, noted_voice):
    async def run() -> None:
        app = app_factory(voice=feed(MOVE_DOWN))
        async with app.run_test(size=(80, 24)) as pilot:
            panel = app.query_one(VoicePanel)
            await until(pilot, lambda: panel.state == "off" and not app.busy)
            lines = app.query_one(Transcript).lines_written
            heard = next(line for line in lines if line.startswith("heard "))
            assert heard.startswith('heard "move down a little"')
            assert "Done: move down." in lines
            assert app.assistant.state.commands_executed == 1
            assert panel.states[:3] == ["starting", "listening", "hearing"]
            assert "deciding" in panel.states and panel.states[-1] == "off"
            assert panel.loudest_db > -40.0  # the meter moved with the voice

    asyncio.run(run())


def test_what_is_heard_while_the_assistant_speaks_is_shown_but_not_acted_on(app_factory):
    async def run() -> None:
        def speaking_feed(assistant):
            voice = feed(MOVE_DOWN)(assistant)
            voice.spoke_recently = lambda: True  # as if espeak-ng were still talking
            return voice

        app = app_factory(voice=speaking_feed)
        async with app.run_test(size=(80, 24)) as pilot:
            panel = app.query_one(VoicePanel)
            await until(pilot, lambda: panel.state == "off")
            lines = app.query_one(Transcript).lines_written
            assert any(line.endswith("ignored: I was speaking") for line in lines)
            assert app.assistant.state.commands_executed == 0

    asyncio.run(run())


def test_leaving_while_the_voice_still_reports_raises_nothing(app_factory, noted_voice):
    """Found by benchmarks tui: a level reported after the panels were gone raised NoMatches."""

    async def run() -> None:
        app = app_factory(voice=feed(MOVE_DOWN))
        async with app.run_test(size=(80, 24)) as pilot:
            panel = app.query_one(VoicePanel)
            await until(pilot, lambda: panel.loudest_db > -100.0)  # it is reporting levels
            await pilot.press("ctrl+c")  # idle: quits
            await pilot.pause(0.3)
        assert app.return_code == 0

    asyncio.run(run())


def test_a_recording_with_no_speech_in_it_says_so_in_the_voice_panel(app_factory, tmp_path):
    import numpy as np
    import soundfile as sf

    quiet = tmp_path / "quiet.wav"
    sf.write(quiet, np.zeros(16_000, dtype=np.int16), 16_000, subtype="PCM_16")

    async def run() -> None:
        app = app_factory(voice=feed(quiet))
        async with app.run_test(size=(80, 24)) as pilot:
            panel = app.query_one(VoicePanel)
            await until(pilot, lambda: panel.state == "off")
            await pilot.pause(0.1)
            assert panel.detail == NO_SPEECH
            assert "No speech was heard in the audio." in app.query_one(Transcript).lines_written
            assert app.assistant.state.commands_executed == 0

    asyncio.run(run())


A_MICROPHONE = InputDevice(0, "USB microphone", 1, 48_000.0, "ALSA", True)


@pytest.mark.parametrize(
    ("typed", "speech", "devices", "expected"),
    [
        (False, None, [A_MICROPHONE], ("mic", None)),
        (False, None, [], (None, render_app("no_microphone"))),
        (True, None, [A_MICROPHONE], (None, None)),
        (False, "take.wav", [], ("take.wav", None)),
    ],
)
def test_the_app_listens_to_a_microphone_by_default_when_there_is_one(
    monkeypatch, typed, speech, devices, expected
):
    monkeypatch.setattr("assistant.speech.microphone.list_input_devices", lambda: devices)
    args = argparse.Namespace(typed=typed, speech=speech)
    assert run_cli.voice_source(args) == expected


def test_without_portaudio_the_app_says_why_it_is_not_listening(monkeypatch):
    def missing():
        raise AudioUnavailable("PortAudio library not found; install libportaudio2")

    monkeypatch.setattr("assistant.speech.microphone.list_input_devices", missing)
    source, note = run_cli.voice_source(argparse.Namespace(typed=False, speech=None))
    assert source is None and "install libportaudio2" in note


def test_no_microphone_is_said_in_the_transcript_and_the_voice_panel(app_factory):
    async def run() -> None:
        app = app_factory(no_microphone=render_app("no_microphone"))
        async with app.run_test(size=(80, 24)) as pilot:
            await pilot.pause(0.1)
            assert render_app("no_microphone") in app.query_one(Transcript).lines_written
            panel = app.query_one(VoicePanel)
            assert panel.state == "off" and panel.hint == "no microphone"
            assert "no microphone" in str(panel.render())

    asyncio.run(run())


def test_the_level_meter_fills_with_the_voice_and_a_quiet_room_repaints_nothing(
    app_factory, noted_voice
):
    async def run() -> None:
        app = app_factory()
        async with app.run_test(size=(80, 24)) as pilot:
            panel = app.query_one(VoicePanel)
            panel.state = "listening"
            await pilot.pause()
            painted = []
            render = panel.render

            def noted():  # what is drawn
                text = render()
                painted.append(str(text))
                return text

            panel.render = noted
            for db in (-100.0, -90.0, -70.0):  # a quiet room: below the meter's floor
                panel.level_db = db
            await pilot.pause()
            assert painted == []
            panel.level_db = -30.0  # a voice: half the meter
            await pilot.pause()
            assert painted[-1].startswith("listening " + "█" * 5 + "░" * 5)
            assert panel.loudest_db == -30.0

    asyncio.run(run())
