"""``grasp-assistant replay``: recordings through the speech pipeline, optionally onto the arm.

What each utterance was heard as (n-best, confidence, command, latency) is printed; with
``--execute`` the dialogue acts on it as it would on speech from the microphone. This is a front
end: it assembles the pipeline and the assistant (``app.py``) and only prints their results.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from assistant.arguments import user_name
from assistant.config import object_names
from assistant.speech.engines import ENGINE_HELP, ENGINES, WHISPER_MODEL_HELP


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``replay`` to the ``grasp-assistant`` parser."""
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
    p.add_argument("--engine", choices=ENGINES, default="auto", help=ENGINE_HELP)
    p.add_argument("--vosk-model", type=Path, default=None, metavar="PATH")
    p.add_argument(
        "--whisper-model", type=Path, default=None, metavar="PATH", help=WHISPER_MODEL_HELP
    )
    p.add_argument("--user", type=user_name, default=None, help="apply this user's taught phrases")
    p.add_argument(
        "--whole", action="store_true", help="each file is one utterance (no endpointing)"
    )
    p.add_argument(
        "--no-denoise", action="store_true", help="PocketSphinx: do not clean the audio first"
    )
    p.add_argument("--execute", action="store_true", help="run the commands on the simulated arm")
    p.add_argument(
        "--object",
        default="spoon",
        choices=object_names(),
        help="the object for --execute (default spoon)",
    )
    p.add_argument("--record", action="store_true", help="with --execute, write a session log")
    p.set_defaults(func=_replay)


def _replay(args: argparse.Namespace) -> int:
    from assistant.app import build_assistant, build_speech_pipeline
    from assistant.config import Config
    from assistant.dialogue.prompts import noise_hint
    from assistant.language.parser import CommandParser
    from assistant.speech.phrases import user_phrases
    from assistant.speech.replay import describe, replay_file
    from assistant.tui.cli import speech_config

    parser = CommandParser()
    if args.user:
        from assistant.language.phrasebook import PhraseBook

        parser = CommandParser(phrasebook=PhraseBook.load(args.user))
    pipeline = build_speech_pipeline(
        speech_config(args), parser=parser, extra_phrases=user_phrases(args.user)
    )
    assistant = None
    if args.execute:
        assistant = build_assistant(
            Config.of(object_name=args.object, user=args.user or "replay", record=args.record)
        )
    failed = 0
    try:
        for path in args.files:
            pcm = {"pcm_rate_hz": args.pcm_rate, "pcm_channels": args.pcm_channels}
            for result in replay_file(path, pipeline, whole=args.whole, **pcm):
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
        pipeline.close()
        if assistant is not None:
            assistant.finish("quit")
            assistant.robot.close()
    if failed:
        print(
            f"replay: {failed} of {len(args.files)} file(s) could not be read (see above)",
            file=sys.stderr,
        )
    return 1 if failed else 0
