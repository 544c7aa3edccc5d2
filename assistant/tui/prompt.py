"""The typed prompt of ``grasp-assistant run --typed``: read lines, show what was understood.

All decisions are the ``Assistant``'s; this module only reads lines and prints replies. Lines are
read on their own thread and each is handled on a worker thread, so that "stop" (or Ctrl-C)
typed while the arm moves halts it at once. Other lines typed during a move wait their turn;
a stop drops them (stop means stop, not "stop, then carry on with what I typed before").
"""

from __future__ import annotations

import queue
import sys
import threading
from collections import deque
from collections.abc import Callable, Iterable, Iterator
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

_POLL_S = 0.02
"""How often the main thread looks for a finished move or a new line, seconds."""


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
        self._source = lines
        self._is_stop = is_stop or self._default_is_stop
        self._lines: queue.Queue[str | None] = queue.Queue()
        self._replies: queue.Queue[Reply | BaseException] = queue.Queue()
        self._worker: threading.Thread | None = None
        assistant.on_message = self._show_now

    def _default_is_stop(self, line: str) -> bool:
        parse = self.assistant.parser.parse(line)
        return parse.kind == "meta" and parse.meta is not None and parse.meta.name == "stop"

    def _show_now(self, message: Message) -> None:
        # Announcements must reach the user before the move they announce starts.
        self.console.print(message.text, style=_STYLES.get(message.key))

    def show_status(self) -> None:
        robot = self.assistant.robot
        self.console.print(
            describe_state(
                robot.state(), robot.object_position(), self.assistant.config.object_name
            ),
            style="dim",
        )

    def _prompt(self) -> None:
        if self._source is None and sys.stdin.isatty():
            self.console.print("[bold]>[/bold] ", end="")

    def run(self) -> int:
        """Loop until the object is grasped, the user quits, or the input ends. Returns 0."""
        source = self._source if self._source is not None else _stdin_lines(sys.stdin)
        reader = threading.Thread(target=self._read, args=(source,), daemon=True)
        self.show_status()
        self._prompt()
        reader.start()
        waiting: deque[str] = deque()
        at_end = False
        try:
            while not self.assistant.done:
                if self._worker is not None and not self._worker.is_alive():
                    self._collect()
                if self._worker is None and waiting:
                    self._start(waiting.popleft())
                    continue
                if self._worker is None and at_end:
                    break
                try:
                    line = self._lines.get(timeout=_POLL_S)
                except queue.Empty:
                    continue
                if line is None:
                    at_end = True
                    continue
                if not line.strip():
                    self._prompt()
                    continue
                if self._worker is not None:
                    if self._is_stop(line):
                        self.assistant.stop_now()
                        waiting.clear()
                    else:
                        waiting.append(line)
                    continue
                self._start(line)
            if self._worker is not None:
                self._worker.join()
                self._collect()
        except KeyboardInterrupt:
            self.assistant.stop_now()
            if self._worker is not None:
                self._worker.join()
            self.console.print("Interrupted: the arm is stopped.", style="bold red")
        if not self.assistant.done:
            self.assistant.finish("quit")
        return 0

    def _read(self, source: Iterable[str]) -> None:
        try:
            for line in source:
                self._lines.put(line.rstrip("\r\n"))
        finally:
            self._lines.put(None)

    def _start(self, line: str) -> None:
        self._worker = threading.Thread(target=self._work, args=(line,), daemon=True)
        self._worker.start()

    def _work(self, line: str) -> None:
        try:
            self._replies.put(self.assistant.handle_text(line, source="typed"))
        except BaseException as e:  # re-raised on the main thread
            self._replies.put(e)

    def _collect(self) -> None:
        assert self._worker is not None
        self._worker.join()
        self._worker = None
        outcome = self._replies.get()
        if isinstance(outcome, BaseException):
            raise outcome
        if outcome.results:
            self.show_status()
        if not self.assistant.done:
            self._prompt()


def _stdin_lines(stream: TextIO) -> Iterator[str]:
    """Lines of standard input, decoded leniently (a stray byte must not end the session)."""
    buffer = getattr(stream, "buffer", None)
    if buffer is None:
        yield from stream
        return
    for raw in buffer:
        yield raw.decode("utf-8", errors="replace")
