"""Voice learning benchmark: one person's takes, heard by Whisper alone and with their own takes.

    .venv/bin/python -m benchmarks voice [--quick]

``../shared/speech-person/`` holds 200 recordings of one person (40 takes each of "one" to
"five", MIT). The person teaches the five words as commands (``TAUGHT``) and then says them,
one take of each word in turn, 40 rounds, as in a session. Each take is decided twice from the
same transcript: by Whisper's confidences alone (``hear.by_confidence``, the assistant without
voice learning) and with the takes kept so far (``hear.decide`` with a ``VoiceMemory``). The
person answers as ``dialogue.voice_takes`` counts it: asked about the word they said, "yes" (the
take is kept); a command carried out that is the one they said, kept; anything else, not.

Figures (``person_`` without and with voice learning, ``_without`` / ``_with``):

- ``right_at_once``: the command said, carried out without a question;
- ``asked_right``, ``asked_wrong``: asked "Did you say ...?" about the word said, or another;
- ``wrong_motion``: another command carried out; ``stop``: heard as a stop (never changed);
- ``asked_then_at_once``: of the takes Whisper alone asks about, of a word with a kept take,
  how many are carried out at once (the issue's "asked about once, heard at once after");
- ``refused_then_asked``: of the takes Whisper alone refuses (neither stop nor a command), of a
  word with a kept take, how many are asked about rightly instead.

Then **other people** (``recordings/fixtures/real/``: Speech Commands' speakers saying command
words and words that are none, PocketSphinx's test sentences) are decided with this person's
takes in memory: ``others_changed``, the decisions that are not what Whisper alone decided,
and ``others_changed_to_a_motion`` of them (must be 0). And the cost: ``match_median_ms``
for one utterance against a full memory.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PERSON_DIR = REPO.parent / "shared" / "speech-person"
TAUGHT = {"one": "move left", "two": "move right", "three": "move up", "four": "move down",
          "five": "close the gripper"}  # fmt: skip
"""What the person teaches each of their words to mean."""


def _takes(quick: bool) -> list[tuple[str, Path]]:
    """The person's takes in the order they say them: a take of each word in turn."""
    by_word: dict[str, list[Path]] = {}
    for line in (PERSON_DIR / "manifest.tsv").read_text().splitlines()[1:]:
        file, word = line.split("\t")
        by_word.setdefault(word, []).append(PERSON_DIR / file)
    rounds = min(len(v) for v in by_word.values())
    order = [(w, by_word[w][i]) for i in range(rounds) for w in TAUGHT]
    return order[:: 2 if quick else 1]


def _outcome(decision, said: tuple, meaning) -> str:
    parse, _, ask = decision
    if parse.is_stop:
        return "stop"
    got = meaning(parse)
    if ask:
        return "asked_right" if got == said else "asked_wrong"
    if parse.kind == "command":
        return "right_at_once" if got == said else "wrong_motion"
    return "refused"


def _person(pipeline, parser, quick: bool) -> tuple[dict[str, object], object]:
    from assistant.speech.hear import by_confidence, decide, meaning
    from assistant.speech.voice import VoiceMemory

    memory = VoiceMemory()
    outcomes = {"without": [], "with": []}
    asked_then, refused_then = [], []
    for word, path in _takes(quick):
        heard = pipeline.hear_file(path)
        said = meaning(parser.parse(word))
        if not heard:
            for k in outcomes:
                outcomes[k].append("nothing")
            continue
        t = heard[0].transcript
        alone = _outcome(by_confidence(t, parser), said, meaning)
        with_voice = _outcome(decide(t, parser, memory), said, meaning)
        outcomes["without"].append(alone)
        outcomes["with"].append(with_voice)
        if word in memory.takes and alone == "asked_right":
            asked_then.append(with_voice == "right_at_once")
        if word in memory.takes and alone == "refused":
            refused_then.append(with_voice == "asked_right")
        if with_voice in ("asked_right", "right_at_once") and t.features is not None:
            memory.add(word, t.features)
    figures: dict[str, object] = {"person_takes": len(outcomes["with"])}
    for k, found in outcomes.items():
        for name in ("right_at_once", "asked_right", "asked_wrong", "wrong_motion", "stop"):
            figures[f"person_{name}_{k}"] = found.count(name) / len(found)
    figures["person_asked_then_at_once"] = sum(asked_then) / max(1, len(asked_then))
    figures["person_asked_then_cases"] = len(asked_then)
    figures["person_refused_then_asked"] = sum(refused_then) / max(1, len(refused_then))
    figures["person_refused_then_cases"] = len(refused_then)
    figures["person_takes_kept"] = sum(len(v) for v in memory.takes.values())
    return figures, memory


def _others(pipeline, parser, memory) -> dict[str, object]:
    from assistant.speech.evaluate import load_manifest, replay_manifest
    from assistant.speech.hear import by_confidence, decide, meaning

    real = [e for e in load_manifest() if e["split"] == "real"]
    changed = to_motion = 0
    timings: list[float] = []
    for r in replay_manifest(pipeline, real):
        for h in r.heard:
            alone = by_confidence(h.transcript, parser)
            t0 = time.perf_counter()
            withv = decide(h.transcript, parser, memory)
            timings.append((time.perf_counter() - t0) * 1e3)
            if (meaning(alone[0]), alone[2]) != (meaning(withv[0]), withv[2]):
                changed += 1
                to_motion += withv[0].kind == "command" and not withv[2]
    return {
        "others_utterances": len(timings),
        "others_changed": changed,
        "others_changed_to_a_motion": to_motion,
        "match_median_ms": statistics.median(timings) if timings else 0.0,
    }


def run(quick: bool = False) -> dict[str, object]:
    if not (PERSON_DIR / "manifest.tsv").is_file():
        return {"person_takes": 0, "note": f"no recordings at {PERSON_DIR}"}
    from assistant.app import build_speech_pipeline
    from assistant.language.parser import CommandParser
    from assistant.language.phrasebook import PhraseBook

    with tempfile.TemporaryDirectory() as folder:
        book = PhraseBook.load("person", Path(folder))
        parser = CommandParser(phrasebook=book)
        for word, command in TAUGHT.items():
            book.teach(word, command, parser)
        with build_speech_pipeline("whisper", parser=parser, extra_phrases=TAUGHT) as pipeline:
            figures, memory = _person(pipeline, parser, quick)
            figures.update(_others(pipeline, parser, memory))
    return figures
