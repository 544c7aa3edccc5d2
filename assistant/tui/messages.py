"""What reaches the Textual app from other threads: the dialogue's output and the voice's.

Each is a Textual ``Message`` wrapping a typed value defined once elsewhere (the dialogue's
``Message`` and events, the ``Reply``, the voice feed's events), posted with the thread-safe
``post_message`` from the worker that produced it; ``while_shown`` guards the app's handlers
of them while it closes.
"""

from __future__ import annotations

import functools
import logging
from collections.abc import Callable
from typing import Any

from textual.css.query import NoMatches
from textual.message import Message

from assistant.dialogue.assistant import Message as AssistantMessage
from assistant.dialogue.assistant import Reply
from assistant.dialogue.types import Event

_LOGGER = logging.getLogger(__name__)


class Said(Message):
    """The assistant said something (an announcement reaches the UI before its move starts)."""

    def __init__(self, said: AssistantMessage) -> None:
        super().__init__()
        self.said = said


class DialogueAdvanced(Message):
    """The state machine took one event: what was heard, an action completed, an inference."""

    def __init__(self, event: Event) -> None:
        super().__init__()
        self.event = event


class Replied(Message):
    """One input has been fully handled; ``source`` is what it was (a line or a ``Heard``)."""

    def __init__(self, reply: Reply | None, source: Any, error: BaseException | None = None):
        super().__init__()
        self.reply = reply
        self.source = source
        self.error = error


class VoiceChanged(Message):
    """The voice feed reported something (``voice_feed.VoiceEvent``)."""

    def __init__(self, event: Any) -> None:
        super().__init__()
        self.event = event


class Logged(Message):
    """A warning from the program's log, shown in the transcript (stderr is the screen)."""

    def __init__(self, text: str) -> None:
        super().__init__()
        self.text = text


def while_shown(handler: Callable[..., None]) -> Callable[..., None]:
    """A handler of what a worker reported that does nothing once the panels are gone (a
    message may still arrive while the app is closing)."""

    @functools.wraps(handler)
    def handle(self: Any, message: Any) -> None:
        try:
            handler(self, message)
        except NoMatches:  # the panels never go away while the app runs
            _LOGGER.debug("%s after the panels were removed", type(message).__name__)

    return handle
