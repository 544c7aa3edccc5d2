"""A folder of sessions seen as the paper's study: users in order, their groups, objects 2..5.

The user order comes from the folder's ``manifest.json`` when it has one (the seed corpus
records the order its users were "run" in, numbered 1..15); otherwise users are ordered by id.
Objects follow the paper: object 2 spoon, 3 tweezers, 4 key, 5 clip; the practice object (comb)
is left out; any other object comes after them, by name. A (user, object) pair may hold several
sessions (a real user's retries); they are kept in file order.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from assistant.config import Group
from assistant.errors import ConfigError, SessionFormatError
from assistant.learning import session_labelled
from assistant.sessions.store import load_session_folder

_LOGGER = logging.getLogger(__name__)

OBJECT_ORDER: tuple[str, ...] = ("spoon", "tweezers", "key", "clip")
"""The paper's objects 2, 3, 4, 5."""
PRACTICE_OBJECTS: frozenset[str] = frozenset({"comb"})
GROUP_ORDER: tuple[str, ...] = tuple(g.value for g in Group)


@dataclass(frozen=True, slots=True)
class StudySession:
    """One session's learner inputs and who/what it was."""

    user: str
    group: str
    object_name: str
    commands: tuple[str, ...]
    stages: tuple[str | None, ...]
    source: str
    """The log file's name."""


@dataclass(slots=True)
class Study:
    """The sessions of a folder, arranged as the paper's study."""

    users: list[str]
    """In study order (the manifest's, else by id)."""
    groups: dict[str, str]
    """user -> beginner | intermediate | advanced."""
    objects: list[str]
    """In the paper's order (objects 2..5), practice objects left out."""
    sessions: dict[tuple[str, str], list[StudySession]] = field(default_factory=dict)
    folder: Path | None = None
    simulated: bool | None = None
    """The manifest's ``simulated`` flag, else whether every session says it was simulated."""

    def of(self, user: str, object_name: str) -> list[StudySession]:
        return self.sessions.get((user, object_name), [])

    def all_sessions(self) -> list[StudySession]:
        """Every session, user by user, object by object (the per-user order)."""
        return [s for u in self.users for o in self.objects for s in self.of(u, o)]

    def users_of(self, group: str) -> list[str]:
        return [u for u in self.users if self.groups.get(u) == group]

    @property
    def group_names(self) -> list[str]:
        present = {self.groups[u] for u in self.users}
        return [g for g in GROUP_ORDER if g in present] + sorted(present - set(GROUP_ORDER))

    def number(self, user: str) -> int:
        """The user's 1-based number in study order."""
        return self.users.index(user) + 1

    def __iter__(self) -> Iterator[StudySession]:
        return iter(self.all_sessions())

    def __len__(self) -> int:
        return sum(len(v) for v in self.sessions.values())


def _manifest_users(manifest: Any) -> list[tuple[str, str | None]]:
    """(user, group) pairs in manifest order, from the shapes a manifest may reasonably take."""
    users = manifest.get("users") if isinstance(manifest, dict) else None
    if users is None and isinstance(manifest, dict):
        users = manifest.get("user_order")
    out: list[tuple[str, str | None]] = []
    if isinstance(users, dict):
        for user, info in users.items():
            group = info.get("group") if isinstance(info, dict) else info
            out.append((str(user), None if group is None else str(group)))
    elif isinstance(users, list):
        for item in users:
            if isinstance(item, dict):
                user = item.get("user", item.get("id", item.get("name")))
                if user is not None:
                    group = item.get("group")
                    out.append((str(user), None if group is None else str(group)))
            else:
                out.append((str(item), None))
    return out


def load_study(folder: Path | str) -> Study:
    """Read every session log under ``folder`` and arrange them as a study.

    Raises:
        ConfigError: no such folder, no session logs, or an unreadable log.
    """
    folder = Path(folder)
    try:
        raw = load_session_folder(folder)
    except SessionFormatError as e:
        raise ConfigError(str(e), key="--sessions") from e
    order: list[tuple[str, str | None]] = []
    simulated: bool | None = None
    manifest_path = folder / "manifest.json"
    if manifest_path.exists():
        try:
            manifest = json.loads(manifest_path.read_text("utf-8"))
            order = _manifest_users(manifest)
            if isinstance(manifest, dict) and "simulated" in manifest:
                simulated = bool(manifest["simulated"])
        except ValueError:
            _LOGGER.warning("%s is not JSON; users ordered by id", manifest_path)
    if simulated is None:
        flags = {s.start.get("simulated") for s in raw}
        simulated = flags.pop() if len(flags) == 1 and None not in flags else None
    groups: dict[str, str] = {u: g for u, g in order if g}
    sessions: dict[tuple[str, str], list[StudySession]] = {}
    seen_objects: set[str] = set()
    for s in raw:
        if s.object_name in PRACTICE_OBJECTS:
            continue
        group = s.group or groups.get(s.user) or "unknown"
        groups.setdefault(s.user, group)
        commands, stages = session_labelled(s)
        item = StudySession(
            s.user, group, s.object_name, tuple(commands), tuple(stages), s.path.name
        )
        sessions.setdefault((s.user, s.object_name), []).append(item)
        seen_objects.add(s.object_name)
    present = {u for u, _ in sessions}
    users = [u for u, _ in order if u in present]
    users += sorted(present - set(users))
    objects = [o for o in OBJECT_ORDER if o in seen_objects]
    objects += sorted(seen_objects - set(OBJECT_ORDER))
    return Study(
        users=users,
        groups=groups,
        objects=objects,
        sessions=sessions,
        folder=folder,
        simulated=simulated,
    )
