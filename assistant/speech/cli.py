"""Sub-commands ``replay``, ``devices`` and ``models``: speech from files, sound cards, model setup.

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

from assistant.speech.engines import ENGINES, WHISPER_MODEL_HELP

_LOGGER = logging.getLogger(__name__)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``replay``, ``devices`` and ``models`` to the ``grasp-assistant`` parser."""
    p = subparsers.add_parser(
        "replay",
        help="recognize audio files as if spoken into the microphone",
        description="For each file: what was heard, the n-best, the confidence, the parsed "
        "command and the latency. With --execute the commands move the simulated arm.",
    )
    p.add_argument(
        "files", nargs="+", metavar="FILE", help="WAV/FLAC/OGG at any rate; - for raw PCM on stdin"
    )
    p.add_argument("--pcm-rate", type=int, default=16_000, help="stdin PCM rate (Hz)")
    p.add_argument("--pcm-channels", type=int, default=1, help="stdin PCM channels")
    p.add_argument("--json", action="store_true", help="one JSON object per utterance and line")
    p.add_argument("--engine", choices=ENGINES, default="auto")
    p.add_argument("--vosk-model", type=Path, default=None, metavar="PATH")
    p.add_argument(
        "--whisper-model", type=Path, default=None, metavar="PATH", help=WHISPER_MODEL_HELP
    )
    p.add_argument("--user", default=None, help="apply this user's taught phrases")
    p.add_argument(
        "--whole", action="store_true", help="each file is one utterance (no endpointing)"
    )
    p.add_argument(
        "--no-denoise", action="store_true", help="do not run RNNoise noise suppression first"
    )
    p.add_argument("--execute", action="store_true", help="run the commands on the simulated arm")
    p.add_argument("--object", default="spoon", help="the object for --execute (default spoon)")
    p.add_argument("--record", action="store_true", help="with --execute, write a session log")
    p.set_defaults(func=_replay)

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


def _replay(args: argparse.Namespace) -> int:
    from assistant.dialogue.prompts import noise_hint
    from assistant.language.parser import CommandParser
    from assistant.speech.engines import make_recognizer
    from assistant.speech.phrases import user_phrases
    from assistant.speech.replay import describe, replay_file

    parser = CommandParser()
    if args.user:
        from assistant.language.phrasebook import PhraseBook

        parser = CommandParser(phrasebook=PhraseBook.load(args.user))
    recognizer = make_recognizer(
        args.engine,
        extra_phrases=user_phrases(args.user),
        vosk_model=args.vosk_model,
        whisper_model=args.whisper_model,
    )
    assistant = None
    if args.execute:
        from assistant.app import build_assistant

        assistant = build_assistant(
            object_name=args.object, user=args.user or "replay", record=args.record
        )
    from assistant.speech.endpoint import EndpointerConfig

    config = EndpointerConfig(denoise=not args.no_denoise)
    failed = 0
    try:
        for path in args.files:
            pcm = {"pcm_rate_hz": args.pcm_rate, "pcm_channels": args.pcm_channels}
            results = replay_file(path, recognizer, parser, whole=args.whole, config=config, **pcm)
            for result in results:
                failed += result.error is not None
                record = result.to_dict()
                lines: list[str] = []
                if assistant is not None and result.heard is not None:
                    reply = assistant.handle_heard(result.heard)
                    lines = list(reply.lines)
                    record["executed"] = [r.ok for r in reply.results]
                    record["replies"] = lines
                if args.json:
                    print(json.dumps(record, ensure_ascii=False))
                else:
                    print(describe(result))
                    hint = noise_hint(record["snr_db"]) if record["kind"] == "rejected" else None
                    for line in lines + ([hint] if hint else []):
                        print(f"    {line}")
                sys.stdout.flush()
                if assistant is not None and assistant.done:
                    break
    finally:
        if assistant is not None:
            assistant.finish("quit")
            close = getattr(assistant.robot, "close", None)
            if close is not None:
                close()
    if failed:
        print(
            f"replay: {failed} of {len(args.files)} file(s) could not be read (see above)",
            file=sys.stderr,
        )
    return 1 if failed else 0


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
    where = args.url or (known.url if known else "?")
    print(f"fetching {args.name} from {where}", file=sys.stderr)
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
