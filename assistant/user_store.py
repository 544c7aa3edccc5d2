"""One person's data: where it lives, what is read of it at the start, what is kept of it after.

A person's taught phrases, learned tables and session logs live in their data folder
(``paths.default_users_dir``/``default_sessions_dir``, or the folders given), with the old
``recordings/users`` still read. A damaged file is kept aside beside itself (never lost, never
overwritten) and the session starts without it, with a notice saying so. What the learner
learned is saved after every command (JSON, atomically), so a crash loses at most the command
in flight. A simulated user has no store: nothing of a person is read or written for them.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from assistant import paths
from assistant.config import LearnerMode, StorageConfig
from assistant.dialogue import messages as m
from assistant.dialogue.assistant import Assistant, Message
from assistant.errors import NotKept
from assistant.sessions.store import new_session_id, user_sessions_dir

if TYPE_CHECKING:
    from assistant.speech.voice import VoiceMemory

_LOGGER = logging.getLogger(__name__)

DAMAGED_SUFFIX = ".damaged"
"""A damaged per-user file is kept beside itself under this suffix (plus a number if taken)."""
PAST_GRASPS_READ = 20
"""How many of a user's most recent session logs are read for the pitch of their last grasp."""


def keep_damaged(path: Path) -> Path:
    """Move a damaged file aside, beside itself (``patterns.json.damaged``, ``.damaged-2``...),
    so nothing of it is lost and the next save does not overwrite it."""
    backup = path.with_name(path.name + DAMAGED_SUFFIX)
    n = 2
    while backup.exists():
        backup = path.with_name(f"{path.name}{DAMAGED_SUFFIX}-{n}")
        n += 1
    path.replace(backup)
    return backup


def _has_tables(folder: Path) -> bool:
    from assistant.learning.intent import PATTERNS_FILE, STAGES_FILE

    return (folder / PATTERNS_FILE).exists() and (folder / STAGES_FILE).exists()


class UserStore:
    """A person's data folders (see the module docstring).

    Args:
        user: the person's name (their folder is its slug).
        storage: where the data and the logs go (None: the user's data folder).
    """

    def __init__(self, user: str, storage: StorageConfig | None = None):
        self.user = user
        self.storage = storage or StorageConfig()
        self.notices: list[Message] = []
        """What the person should be told before the first command (a damaged file...)."""

    # --- where --------------------------------------------------------------------------

    @property
    def users_root(self) -> Path:
        """Where per-user data is kept: the folder given, else the user's data folder."""
        given = self.storage.users_dir
        return paths.default_users_dir() if given is None else Path(given)

    @property
    def sessions_root(self) -> Path:
        """Where people's session logs go: the folder given, else the user's data folder."""
        given = self.storage.sessions_dir
        return paths.default_sessions_dir() if given is None else Path(given)

    @property
    def models_dir(self) -> Path:
        """Where this user's own (extended) tables live: ``<users root>/<user>/``."""
        return user_sessions_dir(self.users_root, self.user)

    @property
    def legacy_dir(self) -> Path | None:
        """The old place of this user's data (``recordings/users``), still read when no folder
        is given and they have nothing in the new place yet; None when a folder is given."""
        if self.storage.users_dir is not None:
            return None
        return user_sessions_dir(paths.USERS_DIR, self.user)

    def learner_dir(self, models_dir: Path | None = None) -> Path:
        """The tables a session starts from: ``models_dir`` if given, else the user's own once
        they have them (the new place, then the old one), else the committed ``models/``."""
        if models_dir is not None:
            return models_dir
        if _has_tables(self.models_dir):
            return self.models_dir
        legacy = self.legacy_dir
        if legacy is not None and _has_tables(legacy):
            return legacy
        return paths.MODELS_DIR

    def new_log(self, object_name: str) -> tuple[str, Path]:
        """A new session's id and log file: the one given, else under the sessions root."""
        path = self.storage.session_path
        if path is not None:
            return Path(path).stem, Path(path)
        session_id = new_session_id(self.user, object_name)
        return session_id, user_sessions_dir(self.sessions_root, self.user) / f"{session_id}.jsonl"

    # --- reading ------------------------------------------------------------------------

    def _damaged(self, path: Path, error: Exception, what: str) -> Path:
        backup = keep_damaged(path)
        _LOGGER.warning("damaged %s %s (%s); kept as %s", what, path, error, backup)
        self.notices.append(Message.of(m.DataDamaged(str(path), str(backup), what)))
        return backup

    def load_learner(
        self, mode: LearnerMode, settings: dict[str, Any], models_dir: Path | None = None
    ) -> Any:
        """The intent engine with ``settings`` (``intent.SETTINGS``), from the tables this
        session starts from; the user's own damaged tables are kept aside, noticed, and the
        committed ones used instead."""
        from assistant.errors import ModelMissing
        from assistant.learning.intent import PATTERNS_FILE, STAGES_FILE, IntentEngine
        from assistant.learning.patterns import PatternTable
        from assistant.learning.stages import StageClassifier

        folder = self.learner_dir(models_dir)
        personal = models_dir is None and folder != paths.MODELS_DIR
        try:
            return IntentEngine.load(folder, mode=mode.value, **settings)
        except ModelMissing:
            if not personal:
                raise
        for name, kind in ((PATTERNS_FILE, PatternTable), (STAGES_FILE, StageClassifier)):
            try:
                kind.load(folder / name)
            except ModelMissing as e:
                self._damaged(folder / name, e, "learned habits")
        return IntentEngine.load(paths.MODELS_DIR, mode=mode.value, **settings)

    def load_own_table(self) -> Any:
        """The table of this person's own commands (``intent.OWN_PATTERNS_FILE``), None when
        they have none yet; a damaged one is kept aside and noticed."""
        from assistant.errors import ModelMissing
        from assistant.learning.intent import OWN_PATTERNS_FILE
        from assistant.learning.patterns import PatternTable

        path = self.models_dir / OWN_PATTERNS_FILE
        if not path.exists():
            return None
        try:
            return PatternTable.load(path)
        except ModelMissing as e:
            self._damaged(path, e, "learned habits")
            return None

    def load_phrasebook(self) -> Any:
        """The phrase book, from the new place or else the old one (saved to the new place);
        a damaged one is kept aside and noticed, and the session starts with no taught
        phrases."""
        from assistant.errors import ConfigError
        from assistant.language.phrasebook import PhraseBook

        default = self.users_root / paths.user_slug(self.user) / "phrases.json"
        try:
            return PhraseBook.load(self.user, self.storage.users_dir)
        except ConfigError as e:
            self._damaged(Path(e.key) if getattr(e, "key", None) else default, e, "taught phrases")
            return PhraseBook(self.user, default)

    def load_voice(self) -> VoiceMemory:
        """The takes of the person's voice (``speech.voice``); a damaged file is kept aside and
        they start afresh."""
        from assistant.errors import ModelMissing
        from assistant.speech.voice import FILE_NAME, VoiceMemory

        path = self.users_root / paths.user_slug(self.user) / FILE_NAME
        try:
            return VoiceMemory.load(path)
        except ModelMissing as e:
            self._damaged(path, e, "voice examples")
            return VoiceMemory(path)

    def past_grasp_pitch(self, object_name: str) -> float | None:
        """The pitch at which this user last grasped this object (their latest grasped
        session's close), for the autonomous approach to end in; None when they never have.
        Reads at most ``PAST_GRASPS_READ`` recent logs; an unreadable one is skipped."""
        from assistant.learning.grasp_history import folder_grasps

        folder = user_sessions_dir(self.sessions_root, self.user)
        for pose in folder_grasps(folder, limit=PAST_GRASPS_READ):  # newest first
            if pose.object_name == object_name:
                return pose.pitch_deg
        return None

    def orientation(self, object_name: str, *, habit: bool = False) -> Any:
        """The predicted grasp orientation (None: nobody grasped it yet), from this user's own
        grasps else everyone's, noticed so the person knows the autonomous move will turn the
        gripper and from what (with ``habit``, that it comes after their first command when
        they grasped it before)."""
        from assistant.learning.grasp_history import predict_orientation

        prediction = predict_orientation(
            self.user, object_name, self.sessions_root, paths.CORPUS_DIR
        )
        if prediction is not None:
            fields = {**prediction.to_dict(), "offset_xy_m": tuple(prediction.offset_xy_m)}
            said = m.OrientationPredicted(object=object_name, habit=habit, **fields)
            self.notices.append(Message.of(said))
        return prediction

    # --- keeping ------------------------------------------------------------------------

    def save_learned(self, assistant: Assistant) -> Path | None:
        """Keep what an offline-learner session learned of this user (JSON, not pickle),
        atomically; None when there is nothing new.

        Raises:
            NotKept: the folder can't be written.
        """
        intent = assistant.intent
        if intent is None or getattr(intent, "mode", None) != LearnerMode.OFFLINE.value:
            return None
        if assistant.state.commands_executed == 0:
            return None  # nothing new was learned
        folder = self.models_dir
        try:
            folder.mkdir(parents=True, exist_ok=True)
            intent.save(folder)  # type: ignore[attr-defined]
        except OSError as e:
            raise NotKept(f"{str(folder)!r}: {e.strerror or e}") from e
        return folder

    def keeper(self, assistant: Assistant) -> Callable[[], None]:
        """The ``after_command`` hook: save, and if the folder can't be written, say so once
        (the session goes on; the end of the session tries again)."""

        def keep() -> None:
            try:
                self.save_learned(assistant)
            except NotKept as e:
                assistant.after_command = None
                if assistant.on_message is not None:
                    assistant.on_message(Message.of(m.NotKept(str(e))))

        return keep
