"""The program's log while the app owns the terminal: its warnings become transcript lines.

Only ``assistant/__main__.py`` configures logging (STYLE 19); this is the handler that stands in
for the terminal's while the screen is Textual's, and ``run_with_log`` swaps it in and back.
"""

from __future__ import annotations

import logging
from typing import Any

from textual.app import App

from assistant.tui.messages import Logged


class TranscriptLog(logging.Handler):
    """The log's warnings as transcript lines while the app owns the terminal (STYLE 19).

    ``run_with_log`` swaps it in for the handlers that write to the terminal, and back afterwards.
    """

    def __init__(self, app: App[Any]) -> None:
        super().__init__(logging.WARNING)
        self._app = app

    def emit(self, record: logging.LogRecord) -> None:
        try:
            self._app.post_message(Logged(f"{record.levelname.lower()}: {record.getMessage()}"))
        except Exception:  # a log line must never take the app down
            self.handleError(record)


def run_with_log(app: App[Any]) -> None:
    """Run the app with the terminal's log handlers replaced by ``TranscriptLog``."""
    root = logging.getLogger()
    terminal = [
        h for h in root.handlers if isinstance(h, logging.StreamHandler) and _is_terminal(h.stream)
    ]
    panel = TranscriptLog(app)
    for handler in terminal:
        root.removeHandler(handler)
    root.addHandler(panel)
    try:
        app.run()
    finally:
        root.removeHandler(panel)
        for handler in terminal:
            root.addHandler(handler)


def _is_terminal(stream: Any) -> bool:
    isatty = getattr(stream, "isatty", None)
    return bool(isatty and isatty())
