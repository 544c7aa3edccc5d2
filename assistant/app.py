"""The one place that builds concrete parts and wires them into an ``Assistant`` (STYLE.md, 24).

Front ends (the typed prompt, speech replay, the corpus generator) call ``build_assistant``;
tests that need a fake part construct ``Assistant`` directly.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterable
from dataclasses import replace
from typing import TYPE_CHECKING, Any

from assistant.config import Config, LearnerMode, SpeechConfig, StorageConfig
from assistant.dialogue.assistant import Assistant
from assistant.dialogue.types import DialogueConfig
from assistant.robot.types import Robot
from assistant.sessions.store import SessionWriter
from assistant.user_store import UserStore

if TYPE_CHECKING:
    from assistant.speech.pipeline import SpeechPipeline

_LOGGER = logging.getLogger(__name__)


def build_assistant(
    config: Config | None = None,
    *,
    robot: Robot | None = None,
    clock: Callable[[], float] | None = None,
    intent: Any | None = None,
) -> Assistant:
    """Build a ready ``Assistant`` from ``config``: the arm reset with the target object.

    Args:
        config: the session's settings (``assistant.config``; default ``Config()``).
        robot: an arm to use; default a new ``PyBulletArm`` (DIRECT, or GUI with
            ``session.gui``; ``session.realtime`` paces it to the wall clock).
        clock: the log's clock; default the wall clock, or for a simulated user the
            simulation's, so that a seeded run reproduces its log byte for byte.
        intent: an already built learner (the usability study's, fitted on other users'
            sessions) instead of loading one; only with the learner on.

    Raises:
        ValueError: an ``intent`` with the learner off.
        ModelMissing: the committed learner tables cannot be read.
    """
    from assistant.language.parser import CommandParser

    config = config or Config()
    session, learner = config.session, config.learner
    if intent is not None and learner.mode is LearnerMode.OFF:
        raise ValueError("an intent engine was given with learner='off'")
    if robot is None:
        from assistant.robot.pybullet_arm import PyBulletArm

        robot = PyBulletArm(gui=session.gui, seed=session.seed, realtime=session.realtime)
    robot.reset(seed=session.seed, object_name=session.object_name)

    store = None if session.simulated else UserStore(session.user, config.storage)
    phrasebook = None if store is None else store.load_phrasebook()
    if learner.mode is not LearnerMode.OFF and intent is None:
        intent = _learner(config, store)
    dialogue = _dialogue_config(config, store)
    writer, session_id = None, None
    if config.storage.record:
        session_id, path = (store or UserStore(session.user, config.storage)).new_log(
            session.object_name
        )
        if clock is None and session.simulated:
            arm = robot
            clock = lambda: arm.state().sim_time_s  # noqa: E731
        writer = SessionWriter(path, clock=clock or time.monotonic)
    assistant = Assistant(
        robot=robot,
        parser=CommandParser(phrasebook=phrasebook),
        config=dialogue,
        writer=writer,
        intent=intent,
        phrasebook=phrasebook,
        session_info=_session_start(config, robot, intent, dialogue, session_id),
        notices=tuple(store.notices) if store is not None else (),
    )
    if store is not None and intent is not None and learner.mode is LearnerMode.OFFLINE:
        assistant.after_command = store.keeper(assistant)
    return assistant


def _learner(config: Config, store: UserStore | None) -> Any:
    """The intent engine of ``config.learner``: the person's tables (else the committed ones),
    their orientation prediction and own table where the settings use them."""
    from assistant import paths
    from assistant.learning.intent import SETTINGS, IntentEngine

    learner = config.learner
    settings = dict(SETTINGS[learner.settings.value])
    if store is None:  # a simulated user: the committed tables, nothing of a person
        folder = learner.models_dir or paths.MODELS_DIR
        return IntentEngine.load(folder, mode=learner.mode.value, **settings)
    if learner.orient:
        habit = bool(settings.get("habit"))
        settings["orientation"] = store.orientation(config.session.object_name, habit=habit)
    if settings.get("personal"):
        settings["own"] = store.load_own_table()
    return store.load_learner(learner.mode, settings, learner.models_dir)


def _dialogue_config(config: Config, store: UserStore | None) -> DialogueConfig:
    """The dialogue's settings: the object, confirming, the motion, and the pitch the
    autonomous approach ends in (the person's last grasp of the object's, or the paper's
    kept pitch)."""
    session = config.session
    dialogue = DialogueConfig(object_name=session.object_name,
                              confirm_autonomous=session.confirm_autonomous,
                              motion=session.motion.value)  # fmt: skip
    if session.paper_approach:
        return replace(dialogue, approach_pitch_deg=None)
    pitch = None if store is None else store.past_grasp_pitch(session.object_name)
    return dialogue if pitch is None else replace(dialogue, approach_pitch_deg=round(pitch, 1))


def _session_start(
    config: Config, robot: Robot, intent: Any, dialogue: DialogueConfig, session_id: str | None
) -> dict[str, Any]:
    """The log's ``session_start`` fields."""
    session, learner = config.session, config.learner
    prediction = getattr(intent, "orientation", None)
    on = learner.mode is not LearnerMode.OFF
    return {
        "session_id": session_id,
        "user": session.user,
        "group": None if session.group is None else session.group.value,
        "object": session.object_name,
        "learner_mode": learner.mode.value,
        "motion": session.motion.value,
        **({"approach_pitch_deg": dialogue.approach_pitch_deg} if on else {}),
        **({} if prediction is None else {"orientation": prediction.to_dict()}),
        "simulated": session.simulated,
        "seed": session.seed,
        "started_at": None
        if session.simulated
        else time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "object_xyz": [round(v, 5) for v in robot.object_position()],
        "start_pose": robot.state().to_dict(),
        **session.extra_start,
    }


def build_speech_pipeline(
    speech: SpeechConfig | str = "auto",
    *,
    parser: Any = None,
    extra_phrases: Iterable[str] = (),
) -> SpeechPipeline:
    """The speech pipeline of ``speech`` (``speech.pipeline``), held to the grammar's phrases.

    Args:
        speech: the speech settings (``config.SpeechConfig``), or just an engine's name
            (``auto``, ``whisper``, ``pocketsphinx``, ``vosk``) with the other defaults.
        parser: the command parser to decide with (default: the grammar's, no taught phrases).
        extra_phrases: phrases the user taught, which the recognizer must be able to hear.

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

    if isinstance(speech, str):
        speech = SpeechConfig(engine=speech)
    recognizer = make_recognizer(
        speech.engine,
        extra_phrases=extra_phrases,
        vosk_model=speech.vosk_model,
        whisper_model=speech.whisper_model,
        meaning=lambda phrase: meaning(parser.parse(phrase)),
    )
    from assistant.speech.phrases import grammar_phrases

    config = EndpointerConfig(mode="push" if speech.push_to_talk else "continuous")
    cleaned = speech.denoise and recognizer.name == "pocketsphinx"
    return SpeechPipeline(recognizer, parser, config=config, denoise=cleaned,
                          stop_check=_stop_check(recognizer.name),
                          phrases_for=grammar_phrases)  # fmt: skip


def session_pipeline(assistant: Assistant, speech: SpeechConfig) -> SpeechPipeline:
    """The speech pipeline of a session: it decides with the session's parser, hears the
    phrases this person taught and, unless ``voice_learning`` is off, by their own takes too,
    which the session keeps adding to."""
    book = assistant.phrasebook
    taught = list(book.phrases()) if book is not None else []
    pipeline = build_speech_pipeline(speech, parser=assistant.parser, extra_phrases=taught)
    if speech.voice_learning and book is not None:
        from assistant.dialogue.voice_takes import VoiceTakes

        # The store the phrase book was read from: <users root>/<slug>/phrases.json.
        store = UserStore(book.user, StorageConfig(users_dir=book.path.parent.parent))
        pipeline.voice = store.load_voice()
        assistant.after_reply = VoiceTakes(pipeline.voice)
    return pipeline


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
