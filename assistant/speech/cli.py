"""Sub-commands ``devices``, ``models`` and ``voice``: sound cards, speech models, and the takes
of a person's voice the assistant keeps.

Heavy imports (PocketSphinx, Vosk, sounddevice) happen inside each ``func`` so ``--help`` stays
fast. Environment failures raise ``AssistantError`` subclasses, which ``assistant.cli`` prints
as one line.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path

from assistant.arguments import user_name

_LOGGER = logging.getLogger(__name__)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``devices``, ``models`` and ``voice`` to the ``grasp-assistant`` parser."""
    d = subparsers.add_parser("devices", help="list the audio input devices")
    d.add_argument(
        "--json", action="store_true", help="the devices as one JSON list ([] when none)"
    )
    d.set_defaults(func=_devices)

    m = subparsers.add_parser("models", help="list or download speech models")
    msub = m.add_subparsers(dest="models_command", metavar="ACTION")
    f = msub.add_parser("fetch", help="download, verify and install a Vosk model")
    f.add_argument("name", help="e.g. vosk-small-en-us")
    f.add_argument("--url", default=None, help="download from here instead")
    f.add_argument("--sha256", default=None, metavar="HEX", help="expected checksum of the archive")
    f.add_argument("--dest", type=Path, default=None, help="models folder (default models/vosk)")
    f.set_defaults(func=_models_fetch)
    ls = msub.add_parser("list", help="known and installed models")
    ls.add_argument("--dest", type=Path, default=None)
    ls.set_defaults(func=_models_list)
    m.set_defaults(func=lambda args: (m.print_help(), 2)[1])

    v = subparsers.add_parser(
        "voice",
        help="the takes of your voice the assistant keeps: list them, or forget them",
        description="Each spoken command you confirmed (yes to 'Did you say ...?') or did not "
        "take back is kept as a take of your voice, so that you are heard as you say it. "
        "Turn it off for a session with run --no-voice-learning.",
    )
    v.add_argument("--user", type=user_name, default="guest", help="whose takes (default guest)")
    v.add_argument(
        "--forget",
        nargs="?",
        const="",
        default=None,
        metavar="PHRASE",
        help="forget the takes of PHRASE, or all of them without one",
    )
    v.add_argument("--users-dir", type=Path, default=None, help="where users' data is kept")
    v.set_defaults(func=_voice)


def _devices(args: argparse.Namespace) -> int:
    from assistant.speech.microphone import list_input_devices

    devices = list_input_devices()
    if args.json:
        # One JSON document, an empty list when there is no device (not an empty output).
        print(json.dumps([{"index": dev.index, "name": dev.name, "channels": dev.channels,
                           "default_rate_hz": dev.default_rate_hz, "hostapi": dev.hostapi,
                           "default": dev.is_default} for dev in devices]))  # fmt: skip
        return 0
    if not devices:
        print("no audio input device found; plug in a microphone, or type your commands")
        return 0
    print("input devices (* = default); pick one with --device INDEX or a part of its name:")
    for dev in devices:
        print(dev.describe())
    return 0


def _models_fetch(args: argparse.Namespace) -> int:
    from assistant.speech.engines import VOSK_DIR
    from assistant.speech.fetch import KNOWN_MODELS, fetch_model

    known = KNOWN_MODELS.get(args.name)
    if args.url or known:  # an unknown name without a URL: fetch_model says what is known
        print(f"fetching {args.name} from {args.url or known.url}", file=sys.stderr)
    progress, finish = _progress_bar()
    try:
        path = fetch_model(
            args.name,
            url=args.url,
            sha256=args.sha256,
            dest=args.dest or VOSK_DIR,
            progress=progress,
        )
    finally:
        finish()
    print(f"installed {path}")
    return 0


def _models_list(args: argparse.Namespace) -> int:
    from assistant.speech.engines import VOSK_DIR
    from assistant.speech.fetch import list_models

    for name, status in list_models(args.dest or VOSK_DIR):
        print(f"{name:<28} {status}")
    print("pocketsphinx-en-us           built in (ships with the pocketsphinx wheel)")
    return 0


def _voice(args: argparse.Namespace) -> int:
    from assistant.config import StorageConfig
    from assistant.user_store import UserStore

    memory = UserStore(args.user, StorageConfig(users_dir=args.users_dir)).load_voice()
    if args.forget is not None:
        phrase = args.forget.strip().lower() or None
        gone = memory.forget(phrase)
        memory.save()
        what = f"of {phrase!r}" if phrase else "of every phrase"
        print(f"forgot {gone} take{'s' if gone != 1 else ''} {what} ({memory.path})")
        return 0
    takes = memory.summary()
    if not takes:
        print(f"no takes of {args.user}'s voice yet ({memory.path})")
        return 0
    print(f"takes of {args.user}'s voice ({memory.path}):")
    for phrase, count in takes.items():
        print(f"  {phrase:<30} {count}")
    return 0


def _progress_bar():
    """A rich progress bar on stderr when it is a terminal, else nothing."""
    if not sys.stderr.isatty():
        return None, lambda: None
    from rich.console import Console
    from rich.progress import BarColumn, DownloadColumn, Progress, TransferSpeedColumn

    bar = Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        DownloadColumn(),
        TransferSpeedColumn(),
        console=Console(stderr=True),
    )
    task = bar.add_task("download", total=None)
    bar.start()

    def update(done: int, total: int | None) -> None:
        bar.update(task, completed=done, total=total)

    return update, bar.stop
