"""The front ends' own sentences (the full-screen app's and the line mode's), beside the
dialogue's (``prompts``): what the screen says of itself, not what the assistant says."""

from __future__ import annotations

from typing import Any

APP_LINES: dict[str, str] = {
    "starting": "Starting the simulator and the learner...",
    "welcome": "Grasp the {object}. {how} a command ('move down a little'), 'help', or 'quit'. "
    "Esc stops the arm.",
    "logging": "Logging this session to {path}",
    "after_move": "(after this move)",
    "once_ready": "(once I'm ready)",
    "dropped": "Not done, because of the stop: {inputs}.",
    "failed": "Something went wrong handling that: {error}",
    "no_speech": "No speech input: {error}",
    "nothing_heard": "No speech was heard in the audio.",
    "no_microphone": "No microphone was found, so I am not listening: type your commands. "
    "('grasp-assistant devices' lists microphones; --speech FILE plays a recording in.)",
    "no_voice_out": "Spoken replies are off: --voice-out needs espeak-ng and a sound output "
    "(none was found); they are only shown.",
    "muted": "Spoken replies muted.",
    "unmuted": "Spoken replies on.",
    "ignored_own_voice": "ignored: I was speaking",
    "voice_out_plain": "--voice-out is for the full-screen app: the line mode leaves speaking "
    "to your screen reader.",
    "narrow": "The window is {cols} columns wide: the scene is drawn from {need}. The Arm panel "
    "still says where the fingers are.",
}
"""The full-screen app's own sentences (``assistant/tui/app.py``), beside the dialogue's."""


def render_app(key: str, **params: Any) -> str:
    """One of the app's sentences.

    >>> render_app("welcome", object="spoon", how="Type").split(". ")[0]
    'Grasp the spoon'
    """
    return APP_LINES[key].format(**params)
