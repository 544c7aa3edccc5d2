"""The conversation loop of ``grasp-assistant run``: take inputs, show what was understood.

All decisions are the ``Assistant``'s; this module only reads inputs (typed lines, or utterances
recognised from a microphone or a file) and prints replies. Inputs are read on their own thread
and each is handled on a worker thread, so that "stop" (or Ctrl-C) said while the arm moves halts
it at once; what happens to an input that arrives meanwhile is the session driver's rule
(``dialogue.driver.InputQueue``), the same as the full-screen app's: live, a stop drops what
waited and says which; a script (typed lines from a pipe or a file) runs in order.
"""

from __future__ import annotations

import queue
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from typing import Generic, TextIO, TypeVar

from rich.console import Console

from assistant.dialogue.assistant import Assistant, Message, Reply
from assistant.dialogue.driver import Halt, InputQueue, Start
from assistant.dialogue.prompts import quoted
from assistant.dialogue.screen_words import render_app
from assistant.robot.views import ObjectView, others_on_table, scene_boxes
from assistant.tui.status import MESSAGE_STYLES, describe_next, describe_state

T = TypeVar("T")

_POLL_S = 0.02
"""How often the main thread looks for a finished move or a new line, seconds."""
QUIT_WINDOW_S = 2.0
"""A second Ctrl-C this soon after the first quits the session (exit 130); the first halts the
arm only."""


class _ReaderFailed:
    """The input stream raised; carried to the main thread in order."""

    def __init__(self, error: BaseException):
        self.error = error


class Conversation(Generic[T]):
    """Drives one ``Assistant`` session from a stream of inputs (lines, utterances...).

    Args:
        assistant: the session to drive.
        inputs: where inputs come from; iterated on a reader thread.
        handle: acts on one input (e.g. ``assistant.handle_text``) and returns the reply.
        is_stop: tells whether an input means "stop", to halt a running move without waiting.
        console: where to print (a rich Console; plain text when not a terminal).
        interactive: show a "> " prompt between inputs.
        script: the inputs are a script, not live (module docstring): each waits for the one
            before it, and nothing is pre-empted or dropped.
        describe: an input as the user said it, to name what a stop dropped (None: unnamed).
        clock: seconds, for telling a second Ctrl-C within ``QUIT_WINDOW_S`` from a first.
    """

    def __init__(
        self,
        assistant: Assistant,
        *,
        inputs: Iterable[T],
        handle: Callable[[T], Reply],
        is_stop: Callable[[T], bool],
        console: Console | None = None,
        interactive: bool = False,
        script: bool = False,
        describe: Callable[[T], str | None] = str,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.assistant = assistant
        self._clock = clock
        self._at_end = False
        self.console = console or Console(highlight=False)
        self._source = inputs
        self._handle_one = handle
        self._interactive = interactive
        self._inputs: InputQueue[T] = InputQueue(is_stop, describe, script)
        self._lines: queue.Queue[T | None] = queue.Queue()
        self._replies: queue.Queue[Reply | BaseException] = queue.Queue()
        self._worker: threading.Thread | None = None
        assistant.on_message = self._show_now

    def _show_now(self, message: Message) -> None:
        # Announcements must reach the user before the move they announce starts.
        self.console.print(message.text, style=MESSAGE_STYLES.get(message.key))

    def show_status(self) -> None:
        robot = self.assistant.robot
        name = self.assistant.config.object_name
        state = robot.state()
        self.console.print(describe_state(state, robot.object_position(), name), style="dim")
        obj = ObjectView.of(robot, name, scene_boxes(name))
        hint = describe_next(state, obj, others_on_table(robot, name))
        if hint is not None:
            self.console.print(f"next: {hint}")

    def _prompt(self) -> None:
        if self._interactive:
            self.console.print("[bold]>[/bold] ", end="")

    def run(self) -> int:
        """Loop until the object is grasped, the user quits, or the input ends.

        Returns 0; or 130 when the user pressed Ctrl-C twice within ``QUIT_WINDOW_S`` (the
        first only halts the arm, as "stop" does, and the session goes on).
        """
        reader = threading.Thread(target=self._read, args=(self._source,), daemon=True)
        self.show_status()
        self._prompt()
        reader.start()
        last_interrupt: float | None = None
        while True:
            try:
                self._loop()
                break
            except KeyboardInterrupt:
                self.assistant.stop_now()
                self._say_dropped(self._inputs.drop())
                now = self._clock()
                if last_interrupt is not None and now - last_interrupt <= QUIT_WINDOW_S:
                    if self._worker is not None:
                        self._worker.join()
                    self.console.print(
                        "Interrupted: the arm is stopped. Goodbye.", style="bold red"
                    )
                    self.assistant.finish("interrupted")
                    return 130
                last_interrupt = now
                self.console.print(
                    "Stopped: the arm holds where it is. Press Ctrl-C again within "
                    f"{QUIT_WINDOW_S:.0f} s to quit.",
                    style="bold red",
                )
            except BaseException:
                # Whatever failed, the arm must not be left moving.
                self.assistant.stop_now()
                if self._worker is not None:
                    self._worker.join()
                raise
        if not self.assistant.done:
            self.assistant.finish("quit")
        return 0

    def _loop(self) -> None:
        """Take inputs and handle them one at a time until the session or the input ends."""
        while not self.assistant.done:
            if self._worker is not None and not self._worker.is_alive():
                self._collect()
                continue
            if self._worker is None and self._at_end:
                return
            try:
                line = self._lines.get(timeout=_POLL_S)
            except queue.Empty:
                continue
            if line is None:
                self._at_end = True
                continue
            if isinstance(line, _ReaderFailed):
                raise line.error
            decision = self._inputs.submit(line)
            if isinstance(decision, Start):
                self._start(decision.item)
            elif isinstance(decision, Halt):
                # Halt now; the stop itself then goes through the dialogue (which cancels the
                # rest of a compound command and logs it) once the interrupted move has
                # returned.
                self.assistant.stop_now()
                self._say_dropped(decision.dropped)
        if self._worker is not None:
            self._worker.join()
            self._collect()

    def _say_dropped(self, dropped: tuple[str, ...]) -> None:
        if dropped:
            self.console.print(render_app("dropped", inputs=quoted(dropped)), style="yellow")

    def _read(self, source: Iterable[T]) -> None:
        try:
            for item in source:
                self._lines.put(item)
        except BaseException as e:  # raised on the main thread, after what came before it
            self._lines.put(_ReaderFailed(e))  # type: ignore[arg-type]
            return
        self._lines.put(None)

    def _start(self, item: T) -> None:
        self._worker = threading.Thread(target=self._work, args=(item,), daemon=True)
        self._worker.start()

    def _work(self, item: T) -> None:
        try:
            self._replies.put(self._handle_one(item))
        except BaseException as e:  # re-raised on the main thread
            self._replies.put(e)

    def _collect(self) -> None:
        assert self._worker is not None
        self._worker.join()
        self._worker = None
        outcome = self._replies.get()
        if isinstance(outcome, BaseException):
            self._inputs.drop()
            self._inputs.finished()
            raise outcome
        if outcome.results:
            self.show_status()
        if not self.assistant.done:
            self._prompt()
        following = self._inputs.finished()
        if following is not None and not self.assistant.done:
            self._start(following)


def typed_prompt(
    assistant: Assistant,
    *,
    lines: Iterable[str] | None = None,
    console: Console | None = None,
    script: bool | None = None,
) -> Conversation[str]:
    """The typed front end: one line per command, from ``lines`` or standard input.

    Args:
        script: the lines are a script (``Conversation``); by default, standard input that is
            not a terminal is one, and ``lines`` given are live (typed as the arm moves).
    """
    interactive = lines is None and sys.stdin.isatty()
    if script is None:
        script = lines is None and not interactive
    source = lines if lines is not None else _stdin_lines(sys.stdin)

    def is_stop(line: str) -> bool:
        parse = assistant.parser.parse(line)
        return parse.is_stop

    return Conversation(
        assistant,
        inputs=(line.rstrip("\r\n") for line in source if line.strip()),
        handle=lambda line: assistant.handle_text(line, source="typed"),
        is_stop=is_stop,
        console=console,
        interactive=interactive,
        script=script,
    )


def _stdin_lines(stream: TextIO) -> Iterator[str]:
    """Lines of standard input, decoded leniently (a stray byte must not end the session)."""
    buffer = getattr(stream, "buffer", None)
    if buffer is None:
        yield from stream
        return
    for raw in buffer:
        yield raw.decode("utf-8", errors="replace")
