"""Build the clip list of the four sets (and set 4's noisy mixes). Main venv, read-only use:

    bash run_all.sh runs: .venv/bin/python prepare.py

Writes clips.json and mixes/*.flac. Expected meanings are plain JSON: [kind, [[prim, mag]...], meta]
or null for "not a command" (must be refused).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

import benchmarks.bench_realnoise as rn
import scripts.make_fixtures as fx
from assistant import paths
from assistant.language.parser import CommandParser
from assistant.speech.evaluate import expectation, load_manifest
from assistant.speech.hear import meaning

HERE = Path(__file__).resolve().parent
REAL = paths.REPO_ROOT.parent / "shared" / "speech-real"
PERSON = paths.REPO_ROOT.parent / "shared" / "speech-person"
SEED = 20261222
SNR_DB = 10
DRAWS = 2  # noisy copies of each clean command clip per noise kind


def plain(key) -> list | None:
    if key is None or key[0] in ("rejected",):
        return None
    kind, cmds, meta = key
    val = lambda v: getattr(v, "value", v)  # noqa: E731
    return [val(kind), [[val(p), val(m)] for p, m in cmds], val(meta)]


def main() -> None:
    parser = CommandParser()
    clips: list[dict] = []
    # set 1: Speech Commands clips, expected meaning = the grammar's parse of the word
    with open(REAL / "manifest.tsv") as f:
        for row in csv.DictReader(f, delimiter="\t"):
            want = plain(meaning(parser.parse(row["word"])))
            clips.append(
                {
                    "id": f"s1/{row['file']}",
                    "set": "s1",
                    "path": str(REAL / row["file"]),
                    "said": row["word"],
                    "want": [want] if want else [],
                    "category": "noncommand" if want is None else "command",
                }
            )
    # set 2: the fixtures' real split
    for e in load_manifest():
        if e["split"] != "real":
            continue
        want = [plain(expectation(s)) for s in e["segments"]]
        clips.append(
            {
                "id": f"s2/{e['file']}",
                "set": "s2",
                "path": str(paths.FIXTURES_DIR / e["file"]),
                "said": e["text"] or "",
                "want": want,
                "category": "noncommand" if e["category"] == "noncommand" else "command",
            }
        )
    # set 3: one person, words one..five (no grammar commands)
    with open(PERSON / "manifest.tsv") as f:
        for row in csv.DictReader(f, delimiter="\t"):
            clips.append(
                {
                    "id": f"s3/{row['file']}",
                    "set": "s3",
                    "path": str(PERSON / row["file"]),
                    "said": row["word"],
                    "want": [],
                    "category": "noncommand",
                }
            )
    # set 4: the command clips of sets 1+2 (the same 14 files) in recorded noise at 10 dB
    rng = np.random.default_rng(SEED)
    noises = {
        "typing": rn.typing(rn.NOISE_S, rng),
        "talker": rn.talkers(rn.NOISE_S, rng, 1),
        "chatter": rn.talkers(rn.NOISE_S, rng, 4),
    }
    out = HERE / "mixes"
    out.mkdir(exist_ok=True)
    seen = set()
    base = [c for c in clips if c["set"] in ("s1", "s2") and c["category"] == "command"]
    for c in base:
        name = Path(c["path"]).name
        if name in seen:  # set 2's Speech Commands clips are set 1's files, byte for byte
            continue
        seen.add(name)
        clean = rn._read(Path(c["path"]))
        for kind in rn.NOISES:
            for k in range(DRAWS):
                f = out / f"{kind}-{SNR_DB}db-{k}-{Path(name).stem}.flac"
                fx.write(f, fx.mix_at(clean, noises[kind], SNR_DB, rng))
                clips.append(
                    {**c, "id": f"s4/{f.name}", "set": "s4", "path": str(f), "noise": kind}
                )
    (HERE / "clips.json").write_text(json.dumps(clips, indent=1))
    from collections import Counter

    print(Counter((c["set"], c["category"]) for c in clips))


if __name__ == "__main__":
    main()
