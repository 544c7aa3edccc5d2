"""The typed prompt of ``grasp-assistant run --typed``: read a line, show what was understood.

All decisions are the ``Assistant``'s; this module only reads lines and prints replies. Each
line is handled in a worker thread so that "stop" (or Ctrl-C) typed while the arm moves halts it
at once; other lines typed meanwhile wait their turn, and are dropped after a stop.
"""

from __future__ import annotations

import queue
import sys
import threading
from collections.abc import Callable, Iterable
from typing import TextIO

from rich.console import Console

from assistant.dialogue.assistant import Assistant, Message, Reply
from assistant.tui.status import describe_state

_STYLES = {
    "rejected": "yellow",
    "refused": "yellow",
    "halted": "bold red",
    "stopped": "bold red",
    "announce_autonomous": "bold magenta",
    "offer_autonomous": "bold magenta",
    "prediction": "cyan",
    "grasped": "bold green",
    "moved": "green",
    "taught": "green",
}


class TypedPrompt:
    """A line-by-line front end for one ``Assistant`` session.

    Args:
        assistant: the session to drive.
        console: where to print (a rich Console; plain text when not a terminal).
        lines: where lines come from; default standard input.
        is_stop: tells whether a line means "stop", to halt a running move without waiting.
    """

    def __init__(
        self,
        assistant: Assistant,
        *,
        console: Console | None = None,
        lines: Iterable[str] | None = None,
        is_stop: Callable[[str], bool] | None = None,
    ):
        self.assistant = assistant
        self.console = console or Console(highlight=False)
        self._lines = lines
        self._is_stop = is_stop or self._default_is_stop
        self._replies: queue.Queue[Reply | BaseException] = queue.Queue()
        assistant.on_message = self._show_now

    def _default_is_stop(self, line: str) -> bool:
        parse = self.assistant.parser.parse(line)
        return parse.kind == "meta" and parse.meta is not None and parse.meta.name == "stop"

    def _show_now(self, message: Message) -> None:
        # Announcements must reach the user before the move they announce starts.
        style = _STYLES.get(message.key)
        self.console.print(message.text, style=style)

    def show_status(self) -> None:
        robot = self.assistant.robot
        self.console.print(
            describe_state(robot.state(), robot.object_position(), self.assistant.config.object_name),
            style="dim",
        )

    def run(self) -> int:
        """Loop until the object is grasped, the user quits, or the input ends. Returns 0."""
        self.show_status()
        source: Iterable[str] = self._lines if self._lines is not None else _stdin_lines(sys.stdin)
        iterator = iter(source)
        try:
            while not self.assistant.done:
                if self._lines is None and sys.stdin.isatty():
                    self.console.print("[bold]>[/bold] ", end="")
                try:
                    line = next(iterator)
                except StopIteration:
                    break
                line = line.rstrip("\n")
                if not line.strip():
                    continue
                self._handle(line, iterator)
        except KeyboardInterrupt:
            self.assistant.stop_now()
            self.console.print("Interrupted: the arm is stopped.", style="bold red")
        if not self.assistant.done:
            self.assistant.finish("quit")
        return 0

    def _handle(self, line: str, iterator: object) -> None:
        worker = threading.Thread(target=self._work, args=(line,), daemon=True)
        worker.start()
        try:
            while worker.is_alive():
                worker.join(timeout=0.05)
        except KeyboardInterrupt:
            self.assistant.stop_now()
            worker.join()
            self.console.print("Interrupted: the arm is stopped.", style="bold red")
        outcome = self._replies.get()
        if isinstance(outcome, BaseException):
            raise outcome
        if outcome.results or outcome.parse.kind == "command":
            self.show_status()

    def _work(self, line: str) -> None:
        try:
            self._replies.put(self.assistant.handle_text(line, source="typed"))
        except BaseException as e:  # reported on the main thread
            self._replies.put(e)


def _stdin_lines(stream: TextIO) -> Iterable[str]:
    """Lines of standard input, decoded leniently (a stray byte must not end the session)."""
    buffer = getattr(stream, "buffer", None)
    if buffer is None:
        yield from stream
        return
    for raw in buffer:
        yield raw.decode("utf-8", errors="replace")
