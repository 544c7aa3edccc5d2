"""``grasp-assistant run``: the main job — a session in which a user grasps an object."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from assistant.arguments import seed, user_name
from assistant.config import (
    Config,
    Group,
    LearnerMode,
    LearnerSettings,
    Motion,
    SpeechConfig,
    object_names,
)
from assistant.speech.engines import ENGINE_HELP, ENGINES, WHISPER_MODEL_HELP

if TYPE_CHECKING:
    from assistant.dialogue.assistant import Assistant


def _values(enum: type) -> tuple[str, ...]:
    return tuple(e.value for e in enum)


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "run",
        help="start a session: command the arm until it grasps the object",
        description=(
            "Start a session: type (or say) commands such as 'move down a little' until the "
            "simulated CRS A255 grasps the object. The session is logged as JSONL."
        ),
    )
    p.add_argument(
        "--typed",
        action="store_true",
        help="type commands only: do not listen (the full-screen app listens to the microphone "
        "when there is one; the line mode types unless --speech is given)",
    )
    p.add_argument(
        "--plain",
        action="store_true",
        help="the line mode (one line per command, for pipes and screen readers) instead of the "
        "full-screen app; chosen by itself when stdin or stdout is not a terminal",
    )
    p.add_argument(
        "--voice-out",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="speak announcements, refusals and 'I didn't catch that' through espeak-ng "
        "(default: on in the full-screen app when espeak-ng is installed and there is a sound "
        "output, off with --plain)",
    )
    p.add_argument(
        "--speech",
        metavar="SOURCE",
        default=None,
        help="what to listen to: 'mic' for the microphone (the full-screen app's default when "
        "there is one), a WAV/FLAC file to play in, or '-' for raw 16 kHz s16le PCM on stdin",
    )
    p.add_argument("--device", default=None, help="microphone by index or (part of its) name")
    p.add_argument(
        "--engine",
        choices=ENGINES,
        default="auto",
        help=ENGINE_HELP,
    )
    p.add_argument("--vosk-model", type=Path, default=None, help="a Vosk model folder")
    p.add_argument(
        "--whisper-model", type=Path, default=None, metavar="PATH", help=WHISPER_MODEL_HELP
    )
    p.add_argument(
        "--push-to-talk", action="store_true", help="press Enter to start and to end speaking"
    )
    p.add_argument(
        "--record-audio", action="store_true", help="save each utterance's audio beside the log"
    )
    p.add_argument(
        "--no-voice-learning",
        action="store_true",
        help="do not keep takes of your voice, nor hear you by them (see: grasp-assistant voice)",
    )
    p.add_argument(
        "--no-denoise",
        action="store_true",
        help="PocketSphinx: do not clean the audio with RNNoise before recognition",
    )
    p.add_argument("--object", default="spoon", choices=object_names(), help="what to grasp")
    p.add_argument(
        "--user",
        type=user_name,
        default="guest",
        help="your name: taught phrases and logs are yours",
    )
    p.add_argument(
        "--group",
        choices=_values(Group),
        default=None,
        help="your experience, recorded with the session",
    )
    p.add_argument(
        "--learner",
        choices=_values(LearnerMode),
        default="offline",
        help="offline (default): predict your next command from the seed corpus and your own "
        "past sessions, and move on its own (announced) when you approach; online: learn from "
        "this session only; off: no learner",
    )
    p.add_argument(
        "--motion",
        choices=_values(Motion),
        default="toward",
        help="how far a move goes: toward (default) moves a fraction of the object's offset "
        "along the direction when the object lies that way, else of its distance; paper: always "
        "a fraction of the straight-line distance (the paper's eq. 1 read literally)",
    )
    p.add_argument(
        "--learner-settings",
        choices=_values(LearnerSettings),
        default="personal",
        help="personal (default): your own habits first, and for an object you grasped before "
        "the gripper is taken there after your first command; arm-aware: as personal, the stage "
        "from your commands' sizes and the arm's pose too; paper: the stage after a command "
        "Phase I predicted right, from the last 2 commands, predictions with p > 0.7; "
        "unfiltered: the stage after every command, from the last 3, p >= 0.7; confident: as "
        "paper, after every command Phase I predicted, right or wrong",
    )
    p.add_argument(
        "--no-orient",
        action="store_true",
        help="the autonomous move keeps the gripper's turn instead of turning it the way you "
        "(else people) grasped the object before",
    )
    p.add_argument(
        "--confirm", action="store_true", help="ask before an autonomous move instead of announcing"
    )
    p.add_argument("--gui", action="store_true", help="show the PyBullet window (needs a display)")
    p.add_argument(
        "--fast",
        action="store_true",
        help="run the simulation as fast as it goes instead of in real time",
    )
    p.add_argument("--seed", type=seed, default=0, help="simulation seed (default 0)")
    p.add_argument(
        "--sessions-dir",
        type=Path,
        default=None,
        help="where logs go (default $XDG_DATA_HOME/grasp-assistant/sessions, i.e. "
        "~/.local/share/grasp-assistant/sessions)",
    )
    p.add_argument(
        "--users-dir",
        type=Path,
        default=None,
        help="where taught phrases and learned habits are kept (default "
        "$XDG_DATA_HOME/grasp-assistant/users; recordings/users, the old place, is still read)",
    )
    p.add_argument("--no-record", action="store_true", help="do not write a session log")
    p.set_defaults(func=_run)


def _run_speech(args: argparse.Namespace, assistant, console) -> int:
    """Speak to the arm; without a usable microphone, say why and carry on typing."""
    import contextlib

    from assistant.app import session_pipeline
    from assistant.errors import AudioUnavailable
    from assistant.tui.prompt import typed_prompt
    from assistant.tui.speech import open_audio, speech_conversation

    pipeline = session_pipeline(assistant, speech_config(args))
    with contextlib.ExitStack() as stack:
        stack.callback(pipeline.close)
        try:
            stream, source = open_audio(
                stack, args.speech, device=args.device, push_to_talk=args.push_to_talk,
                console=console,
            )  # fmt: skip
        except AudioUnavailable as e:
            console.print(f"No speech input: {e}", style="yellow")
            console.print("Carrying on with typed commands instead.", style="yellow")
            return typed_prompt(assistant, console=console).run()
        console.print(f"Listening ({pipeline.name}). Say 'stop' at any time.", style="bold")
        audio_dir = None
        if args.record_audio and assistant.writer is not None:
            audio_dir = assistant.writer.path.with_suffix("")
        return speech_conversation(
            assistant, stream, pipeline, source=source, console=console, audio_dir=audio_dir
        ).run()


def plain_mode(args: argparse.Namespace) -> bool:
    """The line mode when asked for, or when stdin or stdout is not a terminal (a pipe, CI)."""
    import sys

    return bool(args.plain) or not (sys.stdin.isatty() and sys.stdout.isatty())


def _run_app(args: argparse.Namespace) -> Assistant | None:
    """The full-screen app; the session is built after its first frame, speech runs in its
    worker thread. Returns the session (None if it could not be built)."""
    import functools

    from assistant.app import build_assistant, session_pipeline
    from assistant.robot.scene import load_scene
    from assistant.tui.app import GraspApp
    from assistant.tui.speech import MIC
    from assistant.tui.transcript_log import run_with_log
    from assistant.tui.voice_feed import VoiceFeed
    from assistant.tui.voice_out import Speaker

    speaker = None if args.voice_out is False else Speaker()
    if args.voice_out is None and speaker is not None and not speaker.available:
        speaker = None  # on by default only where it is heard; asked for, the app says why not

    source, no_microphone = voice_source(args)

    config = config_of(args)
    speech = speech_config(args, push_to_talk=args.push_to_talk and source == MIC)

    def make_voice(assistant: Assistant) -> VoiceFeed | None:
        if source is None:
            return None
        voice = VoiceFeed(
            source,
            functools.partial(session_pipeline, assistant, speech),
            device=args.device,
            push_to_talk=args.push_to_talk,
        )
        if speaker is not None:
            voice.spoke_recently = speaker.spoke_recently
        return voice

    app = GraspApp(
        lambda: build_assistant(config),
        object_name=args.object,
        object_urdf=load_scene().object(args.object).urdf,
        voice=make_voice if source is not None else None,
        no_microphone=no_microphone,
        speaker=speaker,
        learner_mode=args.learner,
    )
    run_with_log(app)
    return app.assistant


def voice_source(args: argparse.Namespace) -> tuple[str | None, str | None]:
    """What the full-screen app listens to: ``--speech``, else the microphone when there is one.

    Returns:
        The source (None: typed only), and why the app is not listening when it would by
        default (no microphone, or no PortAudio), for the transcript.
    """
    from assistant.dialogue.screen_words import render_app
    from assistant.errors import AudioUnavailable
    from assistant.speech.microphone import list_input_devices
    from assistant.tui.speech import MIC

    if args.typed:
        return None, None
    if args.speech is not None:
        return args.speech, None
    try:
        found = list_input_devices()
    except AudioUnavailable as e:
        return None, render_app("no_speech", error=e)
    return (MIC, None) if found else (None, render_app("no_microphone"))


def config_of(args: argparse.Namespace) -> Config:
    """The session's settings, from ``run``'s arguments: built once, passed down."""
    return Config.of(
        object_name=args.object,
        user=args.user,
        group=args.group,
        gui=args.gui,
        realtime=not args.fast,
        seed=args.seed,
        sessions_dir=args.sessions_dir,
        record=not args.no_record,
        learner=args.learner,
        learner_settings=args.learner_settings,
        confirm_autonomous=args.confirm,
        users_dir=args.users_dir,
        motion=args.motion,
        orient=not args.no_orient,
        **_speech_options(args),
    )


def _speech_options(args: argparse.Namespace) -> dict[str, object]:
    return {
        "engine": args.engine,
        "vosk_model": args.vosk_model,
        "whisper_model": args.whisper_model,
        "push_to_talk": getattr(args, "push_to_talk", False),
        "denoise": not args.no_denoise,
        "voice_learning": not getattr(args, "no_voice_learning", False),
    }


def speech_config(args: argparse.Namespace, **overrides: object) -> SpeechConfig:
    """The speech pipeline's settings, from ``run``'s (or ``replay``'s) arguments."""
    return SpeechConfig(**{**_speech_options(args), **overrides})  # type: ignore[arg-type]


def _run(args: argparse.Namespace) -> int:
    import sys

    from rich.console import Console

    from assistant.app import build_assistant
    from assistant.dialogue.screen_words import render_app
    from assistant.speech.sources import read_audio
    from assistant.tui.prompt import typed_prompt
    from assistant.tui.speech import MIC, STDIN

    # On a terminal, wrap at words (a 80-column line no longer breaks mid-word); in a pipe,
    # one line per message.
    console = Console(highlight=False, soft_wrap=not sys.stdout.isatty())
    if args.speech not in (None, MIC, STDIN) and not args.typed:
        read_audio(args.speech)  # a bad file is one line, before a session (and its log) starts
    if not plain_mode(args):
        assistant = _run_app(args)
        if assistant is not None:
            _finish(args, assistant, console)
        return 0
    config = config_of(args)
    assistant = build_assistant(config)
    try:
        how = "Say" if args.speech is not None and not args.typed else "Type"
        console.print(
            f"[bold]Grasp Assistant[/bold] — grasp the [bold]{args.object}[/bold]. "
            f"{how} a command ('move down a little'), 'help', or 'quit'.",
        )
        for notice in assistant.notices:
            console.print(notice.text, style="yellow")
        if args.voice_out:
            console.print(render_app("voice_out_plain"), style="yellow")
        if assistant.writer is not None:
            console.print(f"Logging this session to {assistant.writer.path}", style="dim")
        if args.speech is not None and not args.typed:
            return _run_speech(args, assistant, console)
        return typed_prompt(assistant, console=console).run()
    finally:
        _finish(args, assistant, console)


def _finish(args: argparse.Namespace, assistant: Assistant, console) -> None:
    """End the session: the log's last event, the arm released, what was learned kept."""
    from assistant.errors import NotKept
    from assistant.user_store import UserStore

    assistant.finish("quit")
    assistant.robot.close()
    try:
        learned = UserStore(args.user, config_of(args).storage).save_learned(assistant)
    except NotKept as e:
        learned = None
        console.print(f"What I learned of your habits could not be kept: {e}", style="yellow")
    if learned is not None:
        console.print(f"What I learned of your habits is kept in {learned}", style="dim")
    if assistant.writer is not None and assistant.writer.path.exists():
        outcome = "grasped" if assistant.grasped else "ended"
        console.print(f"Session {outcome}; log: {assistant.writer.path}", style="dim")
