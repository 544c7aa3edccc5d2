"""Writing and reading session logs: append-only JSONL, flushed per event, tolerant on load.

A crash loses at most the event being written: each event is one ``write`` of a whole line
followed by ``flush`` and ``os.fsync``-free durability (the OS page cache is enough for a
terminal program; a power cut may lose the last second). A file cut mid-line reloads everything
before the cut, and the loader says that it was truncated.
"""

from __future__ import annotations

import json
import logging
import secrets
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from assistant.errors import SessionFormatError
from assistant.paths import user_slug
from assistant.sessions.events import make_event

_LOGGER = logging.getLogger(__name__)


def new_session_id(user: str, object_name: str, *, now: float | None = None) -> str:
    """A session id that never collides: UTC time to the second, user, object, 32 random bits.

    The random suffix makes two sessions started in the same second distinct; the writer also
    opens the file in exclusive mode, so even a collision could not overwrite a log.
    """
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime(time.time() if now is None else now))
    return f"{stamp}-{user_slug(user)}-{user_slug(object_name)}-{secrets.token_hex(4)}"


class SessionWriter:
    """Appends events to one session file, one JSON line each, flushed as it goes.

    Args:
        path: the ``.jsonl`` file; created exclusively (an existing file is never overwritten).
        clock: returns seconds; ``t`` of each event is measured from the first call.
    """

    def __init__(self, path: Path | str, *, clock: Callable[[], float] = time.monotonic):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._clock = clock
        self._t0 = clock()
        self._file: IO[str] | None = open(self.path, "x", encoding="utf-8")  # noqa: SIM115

    def write(self, event_type: str, **fields: Any) -> dict[str, Any]:
        """Append one event and flush it; returns the event as written."""
        if self._file is None:
            raise ValueError(f"session {self.path.name!r} is closed")
        event = make_event(event_type, self._clock() - self._t0, **fields)
        line = json.dumps(event, ensure_ascii=False, separators=(",", ":"), allow_nan=False)
        self._file.write(line + "\n")
        self._file.flush()
        return event

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None

    def __enter__(self) -> SessionWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@dataclass(slots=True)
class Session:
    """A loaded session: its events, and what the loader had to skip."""

    path: Path
    events: list[dict[str, Any]]
    truncated: bool = False
    """True when the last line was cut mid-write and dropped."""
    skipped_lines: list[int] = field(default_factory=list)
    """1-based numbers of other lines that were not valid JSON objects (skipped, reported)."""

    @property
    def start(self) -> dict[str, Any]:
        return self.events[0]

    @property
    def session_id(self) -> str:
        return str(self.start.get("session_id", self.path.stem))

    @property
    def user(self) -> str:
        return str(self.start.get("user", ""))

    @property
    def group(self) -> str | None:
        return self.start.get("group")

    @property
    def object_name(self) -> str:
        return str(self.start.get("object", ""))

    def of_type(self, event_type: str) -> list[dict[str, Any]]:
        return [e for e in self.events if e.get("type") == event_type]

    @property
    def commands(self) -> list[dict[str, Any]]:
        """Executed command events, in order (refused ones included, marked ``ok: false``)."""
        return self.of_type("command")

    @property
    def primitives(self) -> list[str]:
        return [str(c["primitive"]) for c in self.commands]

    @property
    def stages(self) -> list[str | None]:
        return [c.get("stage") for c in self.commands]

    @property
    def grasped(self) -> bool:
        ends = self.of_type("session_end")
        if ends:
            return bool(ends[-1].get("grasped"))
        return any(g.get("success") for g in self.of_type("grasp"))


def load_session(path: Path | str) -> Session:
    """Read a session log, tolerating a truncated last line.

    Raises:
        SessionFormatError: the file has no readable ``session_start`` first event.
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise SessionFormatError(f"cannot read session {str(path)!r}: {e.strerror}") from e
    lines = raw.split(b"\n")
    ends_cleanly = raw.endswith(b"\n")
    events: list[dict[str, Any]] = []
    skipped: list[int] = []
    truncated = False
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        is_last = number == len(lines) or (number == len(lines) - 1 and ends_cleanly)
        try:
            event = json.loads(line.decode("utf-8"))
            if not isinstance(event, dict) or "type" not in event:
                raise ValueError("not an event object")
        except (ValueError, UnicodeDecodeError):
            if is_last and not ends_cleanly:
                truncated = True
            else:
                skipped.append(number)
            continue
        events.append(event)
    if not events or events[0].get("type") != "session_start":
        raise SessionFormatError(
            f"{str(path)!r} is not a session log: its first line is not a session_start event"
        )
    if truncated:
        _LOGGER.warning("session %s: last line was cut mid-write and was dropped", path.name)
    if skipped:
        _LOGGER.warning("session %s: skipped unreadable lines %s", path.name, skipped)
    return Session(path=path, events=events, truncated=truncated, skipped_lines=skipped)


def iter_session_files(folder: Path | str) -> Iterator[Path]:
    """The ``*.jsonl`` session files under ``folder``, sorted by name (stable across machines)."""
    yield from sorted(Path(folder).rglob("*.jsonl"))


def load_sessions(paths: Iterable[Path | str]) -> list[Session]:
    """Load several session logs; a path that is a folder contributes every log under it."""
    sessions: list[Session] = []
    for p in paths:
        p = Path(p)
        files = list(iter_session_files(p)) if p.is_dir() else [p]
        sessions.extend(load_session(f) for f in files)
    return sessions


def load_session_folder(folder: Path | str) -> list[Session]:
    """Every session log under ``folder``, for commands that take ``--sessions DIR``.

    Raises:
        SessionFormatError: no such folder, no ``*.jsonl`` under it, or a file that is not a
            session log (named in the message).
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise SessionFormatError(f"no such folder: {str(folder)!r}")
    sessions = load_sessions([folder])
    if not sessions:
        raise SessionFormatError(f"no session logs (*.jsonl) under {str(folder)!r}")
    return sessions


def user_sessions_dir(root: Path | str, user: str) -> Path:
    """Where a user's own sessions go: ``root/<user-slug>/``."""
    return Path(root) / user_slug(user)
