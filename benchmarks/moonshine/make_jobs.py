"""Moonshine's jobs: every clip whole, and every utterance Whisper's pipeline closed."""

import json
from pathlib import Path

HERE = Path(__file__).resolve().parent
clips = json.loads((HERE / "clips.json").read_text())
wh = json.loads((HERE / "whisper.json").read_text())
(HERE / "jobs_files.json").write_text(
    json.dumps([{"id": c["id"], "path": c["path"]} for c in clips if c["id"] in wh])
)
(HERE / "jobs_utts.json").write_text(
    json.dumps([{"id": u["npy"], "path": u["npy"]} for v in wh.values() for u in v["utts"]])
)
