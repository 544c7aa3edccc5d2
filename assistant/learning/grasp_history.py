"""The grasp history a person's live session predicts its orientation from: their logs, then all.

``OrientationPredictor`` predicts from the final poses of earlier successful grasps of the object,
the user's own first. In a person's ``run`` those come from the recorded session logs: the user's
own folder under the sessions root, the other users' folders beside it, and the seed corpus
(``recordings/corpus``, simulated users, always there on a fresh install), so even a newcomer's
first approach turns the gripper the way people grasped the object. A corpus user is never the
person (its users are named ``corpus/u01``...), so a person who calls themselves "u01" is not
mistaken for a simulated one. Only the most recent ``SESSIONS_READ`` logs of each user's folder
are read, so a long history does not slow the start of a session (the corpus, 60 logs, is read
whole); an unreadable log is skipped.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from dataclasses import replace
from pathlib import Path

from assistant.learning.orientation import (
    GraspPose,
    OrientationPrediction,
    OrientationPredictor,
    grasp_poses,
)

_LOGGER = logging.getLogger(__name__)

SESSIONS_READ = 40
"""How many of a folder's most recent session logs are read for grasps."""
CORPUS_PREFIX = "corpus/"
"""Prefixed to the seed corpus' user ids, which are nobody's own."""


def folder_grasps(
    folder: Path, *, prefix: str = "", limit: int | None = SESSIONS_READ
) -> list[GraspPose]:
    """The successful grasps among ``folder``'s ``limit`` most recent logs (not subfolders),
    the newest first."""
    from assistant.errors import SessionFormatError
    from assistant.sessions.store import load_session

    if not folder.is_dir():
        return []
    sessions = []
    for path in sorted(folder.glob("*.jsonl"), reverse=True)[:limit]:
        try:
            sessions.append(load_session(path))
        except (OSError, ValueError, SessionFormatError):
            _LOGGER.debug("skipping unreadable session %s", path)
    poses = grasp_poses(sessions)
    return [replace(p, user=prefix + p.user) for p in poses] if prefix else poses


def recorded_grasps(
    object_name: str, sessions_root: Path | None, corpus_dir: Path | None
) -> list[GraspPose]:
    """Every recorded successful grasp of ``object_name``: each user's folder under
    ``sessions_root``, then the seed corpus in ``corpus_dir`` (either may be None or missing)."""
    poses: list[GraspPose] = []
    folders: Iterable[Path] = ()
    if sessions_root is not None and Path(sessions_root).is_dir():
        folders = sorted(p for p in Path(sessions_root).iterdir() if p.is_dir())
    for folder in folders:
        poses += folder_grasps(folder)
    if corpus_dir is not None:
        poses += folder_grasps(Path(corpus_dir), prefix=CORPUS_PREFIX, limit=None)
    return [p for p in poses if p.object_name == object_name]


def predict_orientation(
    user: str, object_name: str, sessions_root: Path | None, corpus_dir: Path | None
) -> OrientationPrediction | None:
    """The orientation a person's autonomous approach should end in: from their own earlier
    grasps of the object, else everyone's (``recorded_grasps``); None when nobody grasped it."""
    poses = recorded_grasps(object_name, sessions_root, corpus_dir)
    return OrientationPredictor().fit(poses).predict(user, object_name)
