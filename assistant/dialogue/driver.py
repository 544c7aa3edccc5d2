"""The session's inputs in order, whatever the front end: one rule for the app and the line mode.

Each input (a typed line, a recognised utterance, a key that stands for a line) is handled on a
worker thread, one at a time, so the screen keeps drawing and a stop can halt a move at once.
``InputQueue`` decides what happens to an input that arrives:

- nothing is being handled: it starts;
- live input during a move: a stop halts the arm now, drops what waited (the front end says
  which) and then goes through the dialogue itself (it cancels the rest of a compound command
  and is logged); anything else waits its turn;
- a script (typed lines from a pipe or a file): how fast its lines arrive says nothing of when
  the person meant them, so each waits for the one before it, and a stop stops what moves at
  that point of the script;
- speech that starts during a move halts it (anything said may be a stop; ``speech_halts``).

The front ends only render and forward: they call ``submit`` with each input and ``finished``
when its reply is in, and carry out what ``submit`` returns.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Generic, TypeVar

T = TypeVar("T")


@dataclass(frozen=True, slots=True)
class Start(Generic[T]):
    """Handle ``item`` now."""

    item: T


@dataclass(frozen=True, slots=True)
class Wait(Generic[T]):
    """``item`` waits for what is being handled ("(after this move)")."""

    item: T


@dataclass(frozen=True, slots=True)
class Halt(Generic[T]):
    """Stop the arm now; ``item`` (the stop) is handled once the halted move has returned, and
    the waiting inputs ``dropped`` (as the user said them) are not."""

    item: T
    dropped: tuple[str, ...] = ()


Decision = Start[T] | Wait[T] | Halt[T]


def speech_halts(started_at: float, moving_since: float | None) -> bool:
    """Whether speech that started at ``started_at`` halts the arm moving since
    ``moving_since``: speech begun before the motion is the next command, said while the last
    was being recognised, not a reaction to the motion.

    >>> speech_halts(2.0, 1.5), speech_halts(1.0, 1.5), speech_halts(2.0, None)
    (True, False, False)
    """
    return moving_since is not None and started_at >= moving_since


@dataclass(slots=True)
class InputQueue(Generic[T]):
    """What to do with each input of a session (see the module docstring).

    Args:
        is_stop: whether an input means "stop" (a halt is never held back).
        describe: an input as the user said it, to name what a stop dropped (None: unnamed).
        script: the inputs are a script, not live: nothing is pre-empted or dropped.
    """

    is_stop: Callable[[T], bool]
    describe: Callable[[T], str | None] = str
    script: bool = False
    busy: bool = False
    """An input is being handled (its worker has not reported back)."""
    _waiting: deque[T] = field(default_factory=deque)

    def submit(self, item: T) -> Decision[T]:
        """``item`` arrived: start it, let it wait, or halt what moves for it."""
        if not self.busy:
            self.busy = True
            return Start(item)
        if not self.script and self.is_stop(item):
            dropped = self.drop()
            self._waiting.append(item)
            return Halt(item, dropped)
        self._waiting.append(item)
        return Wait(item)

    def finished(self) -> T | None:
        """The input being handled is done: the next one to start, or None (now idle)."""
        if self._waiting:
            return self._waiting.popleft()
        self.busy = False
        return None

    def drop(self) -> tuple[str, ...]:
        """Forget what waited (a stop, Ctrl-C, the end of the session); returns it as said."""
        names = tuple(name for name in map(self.describe, self._waiting) if name)
        self._waiting.clear()
        return names

    @property
    def waiting(self) -> int:
        """How many inputs wait their turn."""
        return len(self._waiting)
