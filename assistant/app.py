"""The one place that builds concrete parts and wires them into an ``Assistant`` (STYLE.md, 24).

Front ends (the typed prompt, speech replay, the corpus generator) call ``build_assistant``;
tests that need a fake part construct ``Assistant`` directly.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterable
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from assistant import paths
from assistant.dialogue import prompts
from assistant.dialogue.assistant import Assistant, Message
from assistant.dialogue.types import DialogueConfig
from assistant.errors import NotKept
from assistant.paths import user_slug
from assistant.robot.types import Robot
from assistant.sessions.store import SessionWriter, new_session_id, user_sessions_dir

if TYPE_CHECKING:
    from assistant.speech.pipeline import SpeechPipeline

_LOGGER = logging.getLogger(__name__)

LEARNER_MODES = ("off", "offline", "online")


DAMAGED_SUFFIX = ".damaged"
"""A damaged per-user file is kept beside itself under this suffix (plus a number if taken)."""


def users_root(users_dir: Path | None = None) -> Path:
    """Where per-user data is kept: ``users_dir``, else ``$XDG_DATA_HOME/grasp-assistant/users``."""
    return paths.default_users_dir() if users_dir is None else Path(users_dir)


def sessions_root(sessions_dir: Path | None = None) -> Path:
    """Where people's session logs go: ``sessions_dir``, else the user's data folder."""
    return paths.default_sessions_dir() if sessions_dir is None else Path(sessions_dir)


def user_models_dir(user: str, users_dir: Path | None = None) -> Path:
    """Where a user's own (extended) pattern table lives: ``<users root>/<user>/``."""
    return user_sessions_dir(users_root(users_dir), user)


def legacy_users_dir(users_dir: Path | None = None) -> Path | None:
    """The old place of per-user data (``recordings/users``), still read when no folder is
    given and the user has nothing in the new place yet; None when ``users_dir`` is given."""
    return None if users_dir is not None else paths.USERS_DIR


def _has_tables(folder: Path) -> bool:
    from assistant.learning.intent import PATTERNS_FILE, STAGES_FILE

    return (folder / PATTERNS_FILE).exists() and (folder / STAGES_FILE).exists()


def learner_models_dir(
    user: str,
    users_dir: Path | None = None,
    models_dir: Path | None = None,
    *,
    simulated: bool = False,
) -> Path:
    """The tables a session starts from: the user's own once they have one, else the seed's.

    An explicit ``models_dir`` always wins; simulated users never read or write personal tables.
    The user's own tables are looked for in the new place, then in the old one.
    """
    if models_dir is not None:
        return models_dir
    if not simulated:
        own = user_models_dir(user, users_dir)
        if _has_tables(own):
            return own
        legacy = legacy_users_dir(users_dir)
        if legacy is not None and _has_tables(user_sessions_dir(legacy, user)):
            return user_sessions_dir(legacy, user)
    return paths.MODELS_DIR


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


def _load_learner(
    folder: Path, mode: str, notices: list[Message], *, personal: bool, settings: dict[str, Any]
) -> Any:
    """The intent engine from ``folder`` with ``settings`` (``intent.SETTINGS``); damaged
    ``personal`` tables (the user's own) are kept aside, noticed, and the session starts from
    the shared tables instead."""
    from assistant.errors import ModelMissing
    from assistant.learning.intent import PATTERNS_FILE, STAGES_FILE, IntentEngine
    from assistant.learning.patterns import PatternTable
    from assistant.learning.stages import StageClassifier

    try:
        return IntentEngine.load(folder, mode=mode, **settings)
    except ModelMissing:
        if not personal:
            raise
    for name, kind in ((PATTERNS_FILE, PatternTable), (STAGES_FILE, StageClassifier)):
        path = folder / name
        try:
            kind.load(path)
        except ModelMissing as e:
            backup = keep_damaged(path)
            _LOGGER.warning("damaged learner table %s (%s); kept as %s", path, e, backup)
            params = {"path": str(path), "backup": str(backup), "what": "learned habits"}
            notices.append(Message("data_damaged", prompts.render("data_damaged", params), params))
    return IntentEngine.load(paths.MODELS_DIR, mode=mode, **settings)


def _load_phrasebook(user: str, users_dir: Path | None, notices: list[Message]) -> Any:
    """The user's phrase book, from the new place or else the old one (saved to the new place);
    a damaged one is kept aside and noticed, and the session starts with no taught phrases."""
    from assistant.errors import ConfigError
    from assistant.language.phrasebook import PhraseBook

    root = users_root(users_dir)
    try:
        book = PhraseBook.load(user, users_dir)
    except ConfigError as e:
        path = Path(e.key) if getattr(e, "key", None) else root / user_slug(user) / "phrases.json"
        backup = keep_damaged(path)
        _LOGGER.warning("damaged phrase book %s (%s); kept as %s", path, e, backup)
        params = {"path": str(path), "backup": str(backup), "what": "taught phrases"}
        notices.append(Message("data_damaged", prompts.render("data_damaged", params), params))
        book = PhraseBook(user, root / user_slug(user) / "phrases.json")
    return book


def _load_own_table(folder: Path, notices: list[Message]) -> Any:
    """The table of the person's own commands (``intent.OWN_PATTERNS_FILE``), None when they
    have none yet; a damaged one is kept aside and noticed, and the session starts a new one."""
    from assistant.errors import ModelMissing
    from assistant.learning.intent import OWN_PATTERNS_FILE
    from assistant.learning.patterns import PatternTable

    path = folder / OWN_PATTERNS_FILE
    if not path.exists():
        return None
    try:
        return PatternTable.load(path)
    except ModelMissing as e:
        backup = keep_damaged(path)
        _LOGGER.warning("damaged own table %s (%s); kept as %s", path, e, backup)
        params = {"path": str(path), "backup": str(backup), "what": "learned habits"}
        notices.append(Message("data_damaged", prompts.render("data_damaged", params), params))
        return None


PAST_GRASPS_READ = 20
"""How many of a user's most recent session logs are read for the pitch of their last grasp."""


def past_grasp_pitch(user: str, object_name: str, sessions_dir: Path | None = None) -> float | None:
    """The pitch at which this user last grasped this object (their latest grasped session's
    close), for the autonomous approach to end in; None when they never have.

    Reads at most ``PAST_GRASPS_READ`` recent logs; an unreadable one is skipped.
    """
    from assistant.learning.grasp_history import folder_grasps

    folder = user_sessions_dir(sessions_root(sessions_dir), user)
    for pose in folder_grasps(folder, limit=PAST_GRASPS_READ):  # newest first
        if pose.object_name == object_name:
            return pose.pitch_deg
    return None


def _orientation(
    user: str,
    object_name: str,
    sessions_dir: Path | None,
    notices: list[Message],
    *,
    habit: bool = False,
) -> Any:
    """The predicted grasp orientation for a person's session (None: nobody grasped it yet),
    noticed so the person knows the autonomous move will turn the gripper, and from what
    (with ``habit``, that it comes after their first command when they grasped it before)."""
    from assistant.learning.grasp_history import predict_orientation

    prediction = predict_orientation(
        user, object_name, sessions_root(sessions_dir), paths.CORPUS_DIR
    )
    if prediction is not None:
        params = {"object": object_name, **prediction.to_dict(), "habit": habit}
        notices.append(
            Message(
                "orientation_predicted", prompts.render("orientation_predicted", params), params
            )
        )
    return prediction


def _orientation_field(intent: Any) -> dict[str, Any]:
    """The ``session_start`` field of a learner's orientation prediction, if it has one."""
    prediction = getattr(intent, "orientation", None)
    return {} if prediction is None else {"orientation": prediction.to_dict()}


def save_learned(assistant: Assistant, user: str, users_dir: Path | None = None) -> Path | None:
    """Keep what an offline-learner session learned of this user (JSON, not pickle), atomically.

    Called after every command (``Assistant.after_command``), so a crash loses at most the
    command in flight, and once more at the end.

    Raises:
        NotKept: the folder can't be written.
    """
    intent = assistant.intent
    if intent is None or getattr(intent, "mode", None) != "offline":
        return None
    if assistant.state.commands_executed == 0:
        return None  # nothing new was learned
    folder = user_models_dir(user, users_dir)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        intent.save(folder)  # type: ignore[attr-defined]
    except OSError as e:
        raise NotKept(f"{str(folder)!r}: {e.strerror or e}") from e
    return folder


def _keep_learned_after_each_command(
    assistant: Assistant, user: str, users_dir: Path | None
) -> Callable[[], None]:
    """The ``after_command`` hook: save, and if the folder can't be written, say so once (the
    session goes on; the end of the session tries again)."""

    def keep() -> None:
        try:
            save_learned(assistant, user, users_dir)
        except NotKept as e:
            assistant.after_command = None
            params = {"why": str(e)}
            if assistant.on_message is not None:
                assistant.on_message(
                    Message("not_kept", prompts.render("not_kept", params), params)
                )

    return keep


def build_assistant(
    *,
    object_name: str = "spoon",
    user: str = "guest",
    group: str | None = None,
    robot: Robot | None = None,
    gui: bool = False,
    realtime: bool = False,
    seed: int | None = None,
    sessions_dir: Path | None = None,
    session_path: Path | None = None,
    record: bool = True,
    learner: str = "off",
    learner_settings: str = "personal",
    models_dir: Path | None = None,
    confirm_autonomous: bool = False,
    simulated: bool = False,
    users_dir: Path | None = None,
    extra_start: dict[str, Any] | None = None,
    motion: str = "toward",
    intent: Any | None = None,
    paper_approach: bool = False,
    orient: bool = True,
) -> Assistant:
    """Build a ready ``Assistant``: the arm reset with ``object_name`` as the target.

    Args:
        robot: an arm to use; default a new ``PyBulletArm`` (DIRECT, or GUI with ``gui``);
            ``realtime`` paces it to the wall clock so a person can stop a move midway.
        sessions_dir: where the log goes (``<dir>/<user>/<session-id>.jsonl``); default
            the user's data folder (``paths.default_sessions_dir``). ``session_path`` names the
            file exactly instead.
        users_dir: where taught phrases and learned habits are kept; default the user's data
            folder (``paths.default_users_dir``), reading the old ``recordings/users`` too.
        record: False writes no log (``replay`` without ``--record``).
        learner: ``off``, ``offline`` (the saved tables, kept and extended) or ``online``
            (cleared for each session).
        learner_settings: a name in ``assistant.learning.intent.SETTINGS``: ``paper`` (filtered,
            test window 2, p > 0.7) or ``unfiltered`` (test window 3, p >= 0.7).
        simulated: a simulated user; the log's clock is then the simulation clock, so a seeded
            run reproduces its log byte for byte.
        motion: how a translation's size is read, ``toward`` or ``paper``
            (``assistant.robot.motion``); recorded in the log's ``session_start``.
        intent: an already built learner (the usability study's, fitted on other users'
            sessions) to use instead of loading one; only with a ``learner`` other than ``off``.
        paper_approach: the autonomous approach keeps the gripper's pitch, as the paper's did
            (the usability study's study 2), instead of ending pointing down.
        orient: with the learner on, the autonomous approach turns the gripper to the pitch and
            roll, and ends above the point, of this user's earlier successful grasps of the
            object, else everyone's (the sessions root's logs and the seed corpus;
            ``learning.grasp_history``); announced at the start and with each move. On by
            default: in the usability study it saved a quarter of the commands. Not for
            simulated users or a given ``intent`` (the study builds its own).
    """
    from assistant.language.parser import CommandParser
    from assistant.robot.motion import MOTION_MODES

    if motion not in MOTION_MODES:
        raise ValueError(f"expected motion in {MOTION_MODES}, actually: {motion!r}")
    if learner not in LEARNER_MODES:
        raise ValueError(f"expected learner in {LEARNER_MODES}, actually: {learner!r}")
    if robot is None:
        from assistant.robot.pybullet_arm import PyBulletArm

        robot = PyBulletArm(gui=gui, seed=seed, realtime=realtime)
    robot.reset(seed=seed, object_name=object_name)

    notices: list[Message] = []
    phrasebook = None if simulated else _load_phrasebook(user, users_dir, notices)
    parser = CommandParser(phrasebook=phrasebook)

    if intent is not None and learner == "off":
        raise ValueError("an intent engine was given with learner='off'")
    if learner != "off" and intent is None:
        from assistant.learning.intent import SETTINGS

        folder = learner_models_dir(user, users_dir, models_dir, simulated=simulated)
        personal = models_dir is None and folder != paths.MODELS_DIR
        settings = dict(SETTINGS[learner_settings])
        if orient and not simulated:
            habit = bool(settings.get("habit"))
            settings["orientation"] = _orientation(
                user, object_name, sessions_dir, notices, habit=habit
            )
        if settings.get("personal") and not simulated:
            settings["own"] = _load_own_table(user_models_dir(user, users_dir), notices)
        intent = _load_learner(folder, learner, notices, personal=personal, settings=settings)

    writer = None
    session_id = None
    if record:
        if session_path is None:
            session_id = new_session_id(user, object_name)
            session_path = user_sessions_dir(sessions_root(sessions_dir), user) / (
                f"{session_id}.jsonl"
            )
        else:
            session_id = Path(session_path).stem
        arm = robot
        clock = (lambda: arm.state().sim_time_s) if simulated else time.monotonic
        writer = SessionWriter(session_path, clock=clock)

    approach_pitch = None if simulated else past_grasp_pitch(user, object_name, sessions_dir)
    config = DialogueConfig(
        object_name=object_name, confirm_autonomous=confirm_autonomous, motion=motion
    )
    if approach_pitch is not None:
        config = replace(config, approach_pitch_deg=round(approach_pitch, 1))
    if paper_approach:
        config = replace(config, approach_pitch_deg=None)
    info: dict[str, Any] = {
        "session_id": session_id,
        "user": user,
        "group": group,
        "object": object_name,
        "learner_mode": learner,
        "motion": motion,
        **({"approach_pitch_deg": config.approach_pitch_deg} if learner != "off" else {}),
        **_orientation_field(intent),
        "simulated": simulated,
        "seed": seed,
        "started_at": None if simulated else time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "object_xyz": [round(v, 5) for v in robot.object_position()],
        "start_pose": robot.state().to_dict(),
        **(extra_start or {}),
    }
    assistant = Assistant(
        robot=robot,
        parser=parser,
        config=config,
        writer=writer,
        intent=intent,
        phrasebook=phrasebook,
        session_info=info,
        notices=tuple(notices),
    )
    if intent is not None and learner == "offline" and not simulated:
        assistant.after_command = _keep_learned_after_each_command(assistant, user, users_dir)
    return assistant


def build_speech_pipeline(
    engine: str = "auto",
    *,
    parser: Any = None,
    extra_phrases: Iterable[str] = (),
    vosk_model: Path | None = None,
    whisper_model: Path | None = None,
    push_to_talk: bool = False,
    denoise: bool = True,
) -> SpeechPipeline:
    """The speech pipeline for ``engine`` (``speech.pipeline``), held to the grammar's phrases.

    Args:
        parser: the command parser to decide with (default: the grammar's, no taught phrases).
        extra_phrases: phrases the user taught, which the recognizer must be able to hear.
        push_to_talk: utterances are cut by press and release, not by the voice detector.
        denoise: let RNNoise clean the utterances of an engine that needs it (PocketSphinx);
            Whisper always hears the audio as it is (RNNoise's output made it worse).

    Raises:
        ModelMissing, ConfigError: from ``make_recognizer`` (the message says what to do).
    """
    from assistant.speech.endpoint import EndpointerConfig
    from assistant.speech.engines import make_recognizer
    from assistant.speech.pipeline import SpeechPipeline

    if parser is None:
        from assistant.language.parser import CommandParser

        parser = CommandParser()
    from assistant.speech.hear import meaning

    recognizer = make_recognizer(
        engine,
        extra_phrases=extra_phrases,
        vosk_model=vosk_model,
        whisper_model=whisper_model,
        meaning=lambda phrase: meaning(parser.parse(phrase)),
    )
    from assistant.speech.phrases import grammar_phrases

    config = EndpointerConfig(mode="push" if push_to_talk else "continuous")
    cleaned = denoise and recognizer.name == "pocketsphinx"
    return SpeechPipeline(recognizer, parser, config=config, denoise=cleaned,
                          stop_check=_stop_check(recognizer.name),
                          phrases_for=grammar_phrases)  # fmt: skip


def _stop_check(engine_name: str) -> Any:
    """Whisper's ear for "stop" beside an engine that does not weigh it on every utterance.

    None for Whisper itself, or when Whisper's model cannot be loaded (the engine is then alone,
    as before; logged)."""
    if engine_name.startswith("whisper"):
        return None
    from assistant.errors import ModelMissing
    from assistant.speech.phrases import stop_phrases
    from assistant.speech.stopcheck import StopCheck
    from assistant.speech.whisper import WhisperRecognizer

    stops = stop_phrases()
    try:
        return StopCheck(WhisperRecognizer(stops, stop_phrases=stops), stops)
    except ModelMissing as e:
        _LOGGER.warning("no second ear for 'stop' beside %s: %s", engine_name, e)
        return None
