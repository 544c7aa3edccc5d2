"""Spoken replies (espeak-ng): off, and said so, when there is nothing to hear them on."""

from __future__ import annotations

import asyncio

import sounddevice as sd

from assistant.tui import voice_out
from assistant.tui.voice_out import Speaker, sound_output_available
from assistant.tui.widgets import Transcript

SPEAKERS = {"name": "speakers", "max_input_channels": 0, "max_output_channels": 2}
MICROPHONE = {"name": "mic", "max_input_channels": 1, "max_output_channels": 0}


def test_a_sound_output_is_a_device_that_can_play(monkeypatch):
    monkeypatch.setattr(sd, "query_devices", lambda: [MICROPHONE])
    assert not sound_output_available()
    monkeypatch.setattr(sd, "query_devices", lambda: [MICROPHONE, SPEAKERS])
    assert sound_output_available()


def test_with_no_sound_output_nothing_is_spoken_and_the_microphone_is_not_held(monkeypatch):
    """espeak-ng exits 0 and says nothing when there is no sound card; while it "spoke", what
    the user said was ignored as the assistant's own voice."""
    monkeypatch.setattr(voice_out, "sound_output_available", lambda: False)
    speaker = Speaker()
    assert not speaker.available
    speaker.say("Heads up: I'm moving on my own.")
    assert not speaker.spoke_recently()
    speaker.close()


def test_asked_for_but_not_heard_the_app_says_so_at_the_start(monkeypatch, app_factory):
    monkeypatch.setattr(voice_out, "sound_output_available", lambda: False)

    async def run() -> None:
        app = app_factory(speaker=Speaker())
        async with app.run_test(size=(80, 24)) as pilot:
            await pilot.pause()
            lines = app.query_one(Transcript).lines_written
            assert any(line.startswith("Spoken replies are off") for line in lines)

    asyncio.run(run())
