"""The project's Whisper decision on every clip of clips.json (main venv, read-only use):

    bash run_all.sh runs: .venv/bin/python whisper_run.py [N]

For each clip: every Heard of ``pipe.hear_file`` (meaning, ask, stop, transcript text, nbest,
Whisper's free decode as ``spoken()`` writes it), the recognizer's CPU ms on the clip (all its
decodes, drafts included) and on each final utterance, and each utterance's samples saved as
utts/<n>.npy for Moonshine to hear the very same audio. Writes whisper.json.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
from prepare import plain

import assistant.speech.whisper as W
from assistant.app import build_speech_pipeline
from assistant.speech.hear import meaning

HERE = Path(__file__).resolve().parent
FREE: list[str] = []
_unrepeated = W.unrepeated


def _record(text: str) -> str:  # in this process only: what the free decode said
    FREE.append(text)
    return _unrepeated(text)


W.unrepeated = _record


def main() -> None:
    clips = json.loads((HERE / "clips.json").read_text())
    if len(sys.argv) > 1:
        clips = clips[: int(sys.argv[1])]
    (HERE / "utts").mkdir(exist_ok=True)
    pipe = build_speech_pipeline("whisper")
    rec = pipe.recognizer
    per_utt: dict[tuple, float] = {}
    free_of: dict[tuple, str] = {}
    inner = rec.transcribe

    def timed(utterance):
        t0, k = time.process_time(), len(FREE)
        t = inner(utterance)
        key = (utterance.start_s, len(utterance.samples))
        per_utt[key] = (time.process_time() - t0) * 1e3
        free_of[key] = " ".join(FREE[k:])
        return t

    rec.transcribe = timed
    out = {}
    n = 0
    with pipe:
        pipe.hear_file(clips[0]["path"])  # warm-up, not recorded
        for c in clips:
            FREE.clear()
            cpu0 = rec._cpu_s
            t0 = time.process_time()
            heard = pipe.hear_file(c["path"])
            path_ms = (time.process_time() - t0) * 1e3
            utts = []
            for h in heard:
                f = HERE / "utts" / f"{n:05d}.npy"
                n += 1
                np.save(f, np.asarray(h.utterance.samples, np.int16))
                key = (h.utterance.start_s, len(h.utterance.samples))
                utts.append(
                    {
                        "npy": str(f),
                        "meaning": plain(meaning(h.parse)),
                        "ask": bool(h.ask),
                        "stop": bool(h.parse.is_stop),
                        "kind": str(getattr(h.parse.kind, "value", h.parse.kind)),
                        "text": h.transcript.text,
                        "reason": h.transcript.reason,
                        "nbest": [x.to_dict() for x in h.transcript.nbest[:4]],
                        "decode_ms": per_utt.get(key),
                        "free": free_of.get(key),
                        "latency_ms": h.transcript.latency_ms,
                        "audio_s": len(h.utterance.samples) / 16000,
                    }
                )
            out[c["id"]] = {
                "utts": utts,
                "free": list(FREE),
                "decode_ms_all": (rec._cpu_s - cpu0) * 1e3,
                "path_ms": path_ms,
            }
    (HERE / "whisper.json").write_text(json.dumps(out, indent=1))
    print(len(out), "clips,", n, "utterances")


if __name__ == "__main__":
    main()
