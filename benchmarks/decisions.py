"""Whisper's decision on each fixture, on one code path of CTranslate2: for ``bench_speech``.

    .venv/bin/python -m benchmarks.decisions OUT.json [--every N]

CTranslate2 chooses its kernels once per process (``assistant/speech/cpu.py``), so each code path
is decoded in a process of its own, started with its environment: ``bench_speech`` runs this
module under the pinned path, the library's own choice and a lower instruction set, and counts
the clips whose decision differs. A decision is what the dialogue would act on: the meaning of
each utterance heard and whether it was asked about.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SPLITS = ("real", "natural", "tune", "heldout", "none")
"""The manifest's real-voice and synthetic splits (the Korean clips are Vosk's)."""


def entries(every: int = 1) -> list[dict]:
    """The clips decoded: every real one, and every ``every``-th synthetic one."""
    from assistant.speech.evaluate import load_manifest

    manifest = [e for e in load_manifest() if e["split"] in SPLITS]
    real = [e for e in manifest if e["split"] == "real"]
    return real + [e for e in manifest if e["split"] != "real"][::every]


def decide_all(every: int = 1) -> dict[str, object]:
    """Each clip's decisions with Whisper, and the CPU seconds the decoding took."""
    from assistant import paths
    from assistant.app import build_speech_pipeline
    from assistant.speech.cpu import isa_report
    from assistant.speech.evaluate import heard_key

    clips: dict[str, list[list[object]]] = {}
    with build_speech_pipeline("whisper") as pipeline:
        t0 = time.process_time()
        for e in entries(every):
            heard = pipeline.hear_file(paths.FIXTURES_DIR / e["file"])
            clips[e["file"]] = [[repr(heard_key(h)), h.ask] for h in heard]
        cpu_s = time.process_time() - t0
    return {"path": isa_report(), "cpu_s": cpu_s, "clips": clips}


def decide_in_process(env: dict[str, str], every: int, out: Path) -> subprocess.Popen:
    """Start ``decide_all`` in a process of its own with ``env`` added to the environment."""
    import os

    return subprocess.Popen(
        [sys.executable, "-m", "benchmarks.decisions", str(out), "--every", str(every)],
        cwd=REPO,
        env={**os.environ, **env},
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.decisions", description=__doc__)
    parser.add_argument("out", type=Path)
    parser.add_argument("--every", type=int, default=1, help="every N-th synthetic clip")
    args = parser.parse_args(argv)
    args.out.write_text(json.dumps(decide_all(args.every)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
