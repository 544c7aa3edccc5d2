"""The full-screen app's keys: which act now, and what each does (``app.GraspApp.BINDINGS``).

Every key that stands for something said (y, n, u, ?, Tab's guess, Esc's stop) is submitted as
that line (``Typed``), so a key and its words take one path through the session driver.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from textual.widgets import Input

from assistant.dialogue.prompts import PRIMITIVE_NAMES
from assistant.dialogue.screen_words import render_app
from assistant.tui.widgets import LearnerPanel, Transcript, VoicePanel


@dataclass(frozen=True, slots=True)
class Typed:
    """A line the user typed (or a key that stands for one, such as ``u`` for undo)."""

    text: str


class KeyActions:
    """The actions of the app's key bindings, mixed into ``GraspApp``: they read its state
    (``busy``, ``assistant``, ``voice``, ``speaker``) and hand what a key says to its
    ``submit``, as a typed line would be."""

    busy: bool
    assistant: Any
    voice: Any
    speaker: Any

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        typing = isinstance(self.focused, Input)
        if action == "stop":  # on every screen: a stop is never held back
            return self.busy and self.assistant is not None
        if self.screen is not self.screen_stack[0]:
            return action in ("quit", "interrupt") and None  # the palette's own keys act
        if action == "keys":
            return not self.busy and typing
        if action == "type":
            return not typing
        if action == "accept":
            return self.query_one(LearnerPanel).prediction is not None or None
        if action in ("say", "mute", "quit"):
            return not typing
        if action == "talk":
            return self.voice is not None and self.voice.push_to_talk
        return True

    def action_stop(self) -> None:
        self.submit(Typed("stop"))

    def action_interrupt(self) -> None:
        if self.busy:
            self.action_stop()
        else:
            self.exit(0)

    def action_keys(self) -> None:
        """Leave the command line, so that single keys (y, n, u, ?, m, q) act."""
        self.query_one(Transcript).focus()
        self.refresh_bindings()

    def action_type(self) -> None:
        self.query_one("#command", Input).focus()
        self.refresh_bindings()

    def action_accept(self) -> None:
        prediction = self.query_one(LearnerPanel).prediction
        if prediction is not None:
            self.submit(Typed(PRIMITIVE_NAMES.get(prediction, prediction)))

    def action_say(self, text: str) -> None:
        self.submit(Typed(text))

    def action_mute(self) -> None:
        if self.speaker is None or not self.speaker.available:
            self.notify(render_app("no_voice_out"))
            return
        self.speaker.muted = not self.speaker.muted
        if self.speaker.muted:
            self.speaker.hush()
        self.notify(render_app("muted" if self.speaker.muted else "unmuted"))

    def action_talk(self) -> None:
        if self.voice is not None:
            talking = self.voice.talk()
            self.query_one(VoicePanel).state = "hearing" if talking else "deciding"

    async def action_quit(self) -> None:
        if self.busy:
            self._stop_now()
        self.exit(0)
