"""Which utterances become the person's takes of a phrase (``speech.voice``): what they vouched for.

- "yes" to "Did you say 'move left'?": the utterance asked about was "move left";
- a spoken command carried out and not taken back: kept when the next input is neither "undo",
  "no" nor "stop" (which say it was not what they meant, or not how they meant it);
- a taught phrase is a command like the others: its takes are the person's own way of saying it.

Commands only, never "stop", whose rule belongs to the recognizer alone. Typed input counts as
the person's answer ("yes" typed to a spoken question), never as a take: it has no sound.
"""

from __future__ import annotations

import logging
from typing import Any, Protocol

import numpy as np

from assistant.dialogue.messages import DidYouSay
from assistant.language.types import MetaName, ParseKind, ParseResult

_LOGGER = logging.getLogger(__name__)

TAKEN_BACK = (MetaName.UNDO, MetaName.NO)
"""What, said right after a command, means it was not what the person meant."""


class Takes(Protocol):
    """Where takes go (``speech.voice.VoiceMemory``)."""

    def add(self, phrase: str, frames: np.ndarray) -> None: ...

    def save(self) -> None: ...


class VoiceTakes:
    """Called after each reply (``Assistant.after_reply``); keeps what the person vouched for.

    Args:
        memory: the person's takes.
    """

    def __init__(self, memory: Takes):
        self.memory = memory
        self._asked: tuple[str, np.ndarray] | None = None
        self._done: tuple[str, np.ndarray] | None = None
        self.kept = 0
        """Takes kept this session."""

    def __call__(self, heard: Any | None, reply: Any) -> None:
        parse: ParseResult = reply.parse
        name = parse.meta.name if parse.kind is ParseKind.META and parse.meta else None
        asked, self._asked = self._asked, None
        done, self._done = self._done, None
        if asked is not None and name is MetaName.YES:
            self._keep(*asked)
            return
        if done is not None and not parse.is_stop and name not in TAKEN_BACK:
            self._keep(*done)
        take = _take_of(heard)
        if take is None:
            return
        if any(isinstance(m.said, DidYouSay) for m in reply.messages):
            self._asked = take
        elif reply.results and not heard.ask:
            self._done = take

    def _keep(self, phrase: str, frames: np.ndarray) -> None:
        self.memory.add(phrase, frames)
        self.kept += 1
        try:
            self.memory.save()
        except OSError as e:  # the take stays for this session; the next one tries again
            _LOGGER.warning("the voice examples could not be saved: %s", e)


def _take_of(heard: Any | None) -> tuple[str, np.ndarray] | None:
    """The phrase and frames of a spoken command, None for anything else."""
    if heard is None or heard.transcript.features is None:
        return None
    parse: ParseResult = heard.parse
    if parse.kind is not ParseKind.COMMAND or parse.is_stop or not parse.text:
        return None
    return parse.text, heard.transcript.features
