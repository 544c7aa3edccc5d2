"""The person's voice: takes kept, compared, and weighed one step up or down, never to a motion
on a match alone and never from or to a stop."""

from __future__ import annotations

import numpy as np
import pytest

from assistant.config import StorageConfig
from assistant.errors import ModelMissing
from assistant.speech.hear import decide, with_voice
from assistant.speech.types import Hypothesis, Transcript
from assistant.speech.voice import (
    FILE_NAME,
    TAKES_PER_PHRASE,
    VoiceMatch,
    VoiceMemory,
    distance,
    frames_of,
)

DIMS = 16


def _word(seed: int, n: int = 12) -> np.ndarray:
    """A 'word': a random path through feature space, smooth in time."""
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.normal(size=(n, DIMS)), axis=0).astype(np.float32)


def _said(word: np.ndarray, seed: int, stretch: float = 1.0, noise: float = 0.05) -> np.ndarray:
    """Another take of ``word``: slower or faster, a little different."""
    rng = np.random.default_rng(seed)
    at = np.linspace(0, len(word) - 1, max(2, round(len(word) * stretch)))
    frames = np.stack([np.interp(at, np.arange(len(word)), word[:, d]) for d in range(DIMS)], 1)
    return (frames + rng.normal(scale=noise * np.abs(word).mean(), size=frames.shape)).astype(
        np.float32
    )


UP, RIGHT, LEFT = _word(1), _word(2), _word(3)


def _memory(path=None) -> VoiceMemory:
    memory = VoiceMemory(path)
    memory.add("three", _said(UP, 10))
    memory.add("two", _said(RIGHT, 11))
    return memory


def _t(*hyps: tuple[str, float], reason: str | None = None, features=None) -> Transcript:
    nbest = tuple(Hypothesis(t, c) for t, c in hyps)
    return Transcript(nbest[0].text, nbest[0].confidence, nbest, "whisper", 0.0, 0.0, reason,
                      features=features)  # fmt: skip


def test_a_take_said_slower_is_nearer_its_word_than_another_word():
    take = _said(UP, 5, stretch=1.5)
    assert distance(UP, UP) == 0.0
    assert distance(take, UP) < distance(take, RIGHT)
    assert distance(take, UP) == pytest.approx(distance(UP, take))


def test_the_encoder_frames_of_the_speech_are_pooled_in_pairs():
    encoded = np.arange(10 * 4, dtype=np.float32).reshape(10, 4)
    frames = frames_of(encoded, n_samples=320 * 5)  # 5 frames of speech, then the padding
    assert frames.shape == (2, 4)
    assert np.allclose(frames[0], encoded[:2].mean(0))


def test_a_match_needs_takes_of_two_phrases_and_names_the_nearest():
    memory = VoiceMemory()
    memory.add("three", _said(UP, 10))
    assert memory.match(_said(UP, 20)) is None  # no other phrase: no margin to measure
    memory.add("two", _said(RIGHT, 11))
    match = memory.match(_said(UP, 20, stretch=0.8))
    assert match is not None and match.phrase == "three" and match.close and match.agrees


def test_a_margin_is_measured_anew_when_the_takes_change():
    memory = _memory()
    said = _said(UP, 21)
    wide = memory.match(said).margin
    assert memory.match(said).margin == wide  # kept between utterances
    memory.add("one", _said(UP, 22, noise=0.2))  # another phrase said much like "three"
    assert memory.match(said).margin < wide


def test_takes_are_kept_newest_saved_without_pickle_and_forgotten(tmp_path):
    path = tmp_path / "ann" / FILE_NAME
    memory = _memory(path)
    for seed in range(TAKES_PER_PHRASE + 2):
        memory.add("three", _said(UP, 100 + seed))
    memory.save()
    with np.load(path, allow_pickle=False) as data:
        assert "format" in data.files
    again = VoiceMemory.load(path)
    assert again.summary() == {"three": TAKES_PER_PHRASE, "two": 1}
    assert np.allclose(again.takes["three"][-1], memory.takes["three"][-1], atol=1e-2)
    assert again.forget("three") == TAKES_PER_PHRASE and again.summary() == {"two": 1}
    assert again.forget() == 1 and again.summary() == {}


def test_a_damaged_file_is_kept_aside_and_the_person_starts_afresh(tmp_path):
    from assistant.user_store import UserStore

    folder = tmp_path / "ann"
    folder.mkdir()
    (folder / FILE_NAME).write_bytes(b"PK\x03\x04 not a zip at all")
    with pytest.raises(ModelMissing, match="damaged"):
        VoiceMemory.load(folder / FILE_NAME)
    memory = UserStore("ann", StorageConfig(users_dir=tmp_path)).load_voice()
    assert memory.summary() == {} and memory.path == folder / FILE_NAME
    assert [p.name for p in folder.iterdir() if p.name != FILE_NAME]  # the old one, aside


@pytest.fixture
def taught(tmp_path):
    """A parser whose person taught "three" (move up) and "two" (move right)."""
    from assistant.language.parser import CommandParser
    from assistant.language.phrasebook import PhraseBook

    book = PhraseBook.load("ann", tmp_path)
    parser = CommandParser(phrasebook=book)
    for word, command in (("three", "move up"), ("two", "move right")):
        book.teach(word, command, parser)
    return parser


def test_two_ears_that_agree_carry_out_what_whisper_only_asked_about(taught):
    t = _t(("three", 0.7), ("sorry", 0.3), features=_said(UP, 30))
    assert decide(t, taught)[2]  # Whisper alone asks
    parse, _, ask = decide(t, taught, _memory())
    assert parse.text == "three" and not ask


def test_a_take_close_to_a_phrase_turns_a_refusal_into_a_question_never_a_motion(taught):
    t = _t(("sorry", 0.99), ("wait", 0.01), reason="out_of_grammar", features=_said(UP, 31))
    assert decide(t, taught)[0].kind == "rejected"
    parse, _, ask = decide(t, taught, _memory())
    assert parse.text == "three" and ask


def test_a_take_close_to_another_phrase_turns_a_motion_into_a_question(taught):
    t = _t(("move right", 0.99), features=_said(UP, 32))
    parse, _, ask = decide(t, taught, _memory())
    assert parse.text == "three" and ask


def test_a_stop_is_never_changed_and_a_sure_meta_never_overruled(taught):
    stop = _t(("move up", 0.85), ("stop", 0.15), features=_said(UP, 33))
    assert decide(stop, taught, _memory())[0].is_stop
    yes = _t(("yes", 0.99), features=_said(UP, 34))
    parse, _, ask = decide(yes, taught, _memory())
    assert parse.kind == "meta" and not ask


def test_far_from_every_take_whisper_decides_alone(taught):
    far = VoiceMatch("three", distance=0.5, margin=0.6)  # agrees, not close
    refused = _t(("sorry", 0.99), reason="out_of_grammar")
    decision = decide(refused, taught)
    assert with_voice(decision, far, refused, taught) == decision
    assert with_voice(decision, None, refused, taught) == decision
    stranger = _t(("sorry", 0.99), reason="out_of_grammar", features=_said(LEFT, 35))
    assert decide(stranger, taught, _memory())[0].kind == "rejected"


def test_the_voice_command_lists_and_forgets_a_persons_takes(tmp_path, capsys):
    from assistant.cli import main

    memory = _memory(tmp_path / "ann" / FILE_NAME)
    memory.save()
    assert main(["voice", "--user", "ann", "--users-dir", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "three" in out and "two" in out
    assert main(["voice", "--user", "ann", "--users-dir", str(tmp_path), "--forget", "two"]) == 0
    assert "forgot 1 take of 'two'" in capsys.readouterr().out
    assert VoiceMemory.load(tmp_path / "ann" / FILE_NAME).summary() == {"three": 1}
    assert main(["voice", "--user", "ann", "--users-dir", str(tmp_path), "--forget"]) == 0
    main(["voice", "--user", "ann", "--users-dir", str(tmp_path)])
    assert "no takes of ann's voice yet" in capsys.readouterr().out.splitlines()[-1]


def test_run_takes_no_voice_learning():
    from assistant.cli import build_parser
    from assistant.tui.cli import speech_config

    args = build_parser().parse_args(["run", "--no-voice-learning"])
    assert speech_config(args).voice_learning is False
    assert speech_config(build_parser().parse_args(["run"])).voice_learning is True
