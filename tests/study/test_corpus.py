"""Corpus generation on the real arm, parser and assistant: outcomes, labels, determinism."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from assistant import paths
from assistant.errors import AssistantError
from assistant.language.parser import CommandParser
from assistant.language.types import Command
from assistant.sessions import STAGES, load_session, load_sessions
from assistant.study.corpus import DEFAULT_SEED, OBJECTS, generate_corpus, load_manifest, roster

SMALL_SEED = 11
SMALL_OBJECTS = ("spoon", "clip")


def _small_users(seed: int) -> list[str]:
    """One user of each group (the first of each in the roster)."""
    firsts: dict[str, str] = {}
    for p in roster(seed):
        firsts.setdefault(p.group, p.user)
    return sorted(firsts.values())


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """Three users (one per group) x two objects, generated twice into separate folders."""
    users = _small_users(SMALL_SEED)
    a = tmp_path_factory.mktemp("corpus_a")
    b = tmp_path_factory.mktemp("corpus_b")
    ra = generate_corpus(SMALL_SEED, a, users=users, objects=SMALL_OBJECTS, backend="assistant")
    rb = generate_corpus(SMALL_SEED, b, users=users, objects=SMALL_OBJECTS, backend="assistant")
    return a, b, ra, rb


def test_same_seed_gives_identical_bytes(small):
    a, b, _, _ = small
    names = sorted(p.name for p in a.iterdir())
    assert names == sorted(p.name for p in b.iterdir())
    assert len([n for n in names if n.endswith(".jsonl")]) == 6
    for name in names:
        if name == "manifest.json":
            continue
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    ma = json.loads((a / "manifest.json").read_text())
    mb = json.loads((b / "manifest.json").read_text())
    assert ma.pop("created_with") != mb.pop("created_with")  # it names the output folder
    assert ma == mb


def test_every_session_ends_in_a_physical_grasp_or_a_recorded_give_up(small):
    a, _, result, _ = small
    for session in load_sessions([a]):
        end = session.of_type("session_end")
        assert len(end) == 1, session.path.name
        reason = end[0]["reason"]
        assert reason in {"grasped", "gave_up"}
        last = session.commands[-1]
        if reason == "grasped":
            # Grasped means the simulator saw both pads on the object and it lifted with them.
            assert session.grasped
            assert [g["success"] for g in session.of_type("grasp")] == [True]
            assert last["pose_after"]["holding"] == session.object_name
        else:
            assert not session.grasped
            assert last["pose_after"]["holding"] is None
    assert result.manifest["counts"]["grasped"] + result.manifest["counts"]["gave_up"] == 6


def test_every_command_has_a_stage_and_a_phrase_that_parses_to_it(small):
    a, _, _, _ = small
    parser = CommandParser()
    for session in load_sessions([a]):
        utterances = session.of_type("utterance")
        commands = session.commands
        assert len(utterances) == len(commands) > 0
        for said, command in zip(utterances, commands, strict=True):
            assert command["stage"] in STAGES
            assert said["source"] == "simulated"
            parsed = parser.parse(said["text"])
            assert parsed.kind == "command"
            recorded = Command.from_dict(command)
            assert parsed.commands == (recorded,)
        assert session.start["simulated"] is True
        assert session.start["started_at"] is None


def test_manifest_describes_the_run(small):
    a, _, result, _ = small
    manifest = load_manifest(a)
    assert manifest == result.manifest
    assert manifest["simulated"] is True
    assert manifest["seed"] == SMALL_SEED
    assert manifest["practice_kept"] is False
    assert [u["user"] for u in manifest["users"]] == _small_users(SMALL_SEED)
    assert all(u["practice_commands"] > 0 for u in manifest["users"])
    files = sorted(s["file"] for s in manifest["sessions"])
    assert files == sorted(p.name for p in a.glob("*.jsonl"))
    assert manifest["counts"]["commands"] == sum(s["commands"] for s in manifest["sessions"])


def test_an_existing_corpus_is_not_overwritten(small):
    a, _, _, _ = small
    with pytest.raises(AssistantError, match="already holds a corpus"):
        generate_corpus(SMALL_SEED, a, users=["u01"], objects=("key",), backend="assistant")


def test_unknown_users_are_refused(tmp_path):
    with pytest.raises(AssistantError, match="no such simulated users"):
        generate_corpus(1, tmp_path, users=["u99"])


# --- the committed corpus -----------------------------------------------------------------

COMMITTED = paths.CORPUS_DIR


@pytest.fixture(scope="module")
def committed():
    manifest = load_manifest(COMMITTED)
    if manifest is None:
        pytest.fail(
            "recordings/corpus/manifest.json is missing: run `grasp-assistant corpus generate`"
        )
    return manifest


def test_committed_corpus_is_complete_and_marked_simulated(committed):
    assert committed["simulated"] is True
    assert committed["seed"] == DEFAULT_SEED
    assert committed["counts"]["sessions"] == 60
    assert committed["counts"]["users"] == 15
    assert committed["objects"] == list(OBJECTS)
    files = sorted(p.name for p in COMMITTED.glob("*.jsonl"))
    assert files == sorted(s["file"] for s in committed["sessions"])
    assert len(files) == 60


def test_committed_corpus_keeps_the_papers_group_ordering(committed):
    """Beginners need more commands per object than intermediates, who need more than advanced."""
    from assistant.study.stats import corpus_stats

    stats = corpus_stats(COMMITTED)
    means = stats.mean_commands_per_group
    assert means["beginner"] > means["intermediate"] > means["advanced"]
    assert means == committed["mean_commands_per_group"]
    assert stats.sessions == 60
    assert stats.grasped + stats.gave_up == 60
    assert set(stats.stage_share) == set(STAGES)
    assert stats.unlabelled == 0


def test_committed_corpus_regenerates_byte_for_byte(committed, tmp_path):
    """A subset (one user of each group, two objects) regenerates the committed files exactly."""
    users = _small_users(DEFAULT_SEED)
    generate_corpus(DEFAULT_SEED, tmp_path, users=users, objects=SMALL_OBJECTS, backend="assistant")
    assert committed["backend"] == "assistant"
    for user in users:
        for name in SMALL_OBJECTS:
            file = f"{user}-{name}.jsonl"
            assert (tmp_path / file).read_bytes() == (COMMITTED / file).read_bytes(), file
    regenerated = json.loads((tmp_path / "manifest.json").read_text())
    kept = {u["user"]: u for u in committed["users"]}
    for entry in regenerated["users"]:
        assert entry == kept[entry["user"]]


def test_committed_sessions_load_cleanly():
    for path in sorted(COMMITTED.glob("*.jsonl"))[:12]:
        session = load_session(Path(path))
        assert not session.truncated
        assert not session.skipped_lines


def test_direct_fallback_writes_the_same_session_as_the_assistant(tmp_path):
    """The fallback driver (no dialogue) makes the same moves and logs the documented fields."""
    via_assistant = tmp_path / "assistant"
    direct = tmp_path / "direct"
    generate_corpus(SMALL_SEED, via_assistant, users=["u02"], objects=("spoon",))
    generate_corpus(SMALL_SEED, direct, users=["u02"], objects=("spoon",), backend="direct")
    a = load_session(via_assistant / "u02-spoon.jsonl")
    d = load_session(direct / "u02-spoon.jsonl")

    def moves(s):
        return [(c["primitive"], c["magnitude"], c["stage"], c["ok"], c["pose_after"]) for c in
                s.commands]  # fmt: skip

    assert moves(a) == moves(d)
    assert a.grasped == d.grasped
    documented = {"index", "primitive", "magnitude", "factor", "distance_m", "phrase", "ok",
                  "reason", "pose_before", "pose_after", "stage", "prediction"}  # fmt: skip
    assert documented <= set(d.commands[0])
    assert load_manifest(direct)["backend"] == "direct"


def test_a_user_who_runs_out_of_commands_gives_up_and_it_is_recorded(tmp_path):
    result = generate_corpus(SMALL_SEED, tmp_path, users=["u01"], objects=("spoon",), cap=4)
    session = load_session(tmp_path / "u01-spoon.jsonl")
    assert len(session.commands) == 4
    assert [e["reason"] for e in session.of_type("session_end")] == ["gave_up"]
    assert not session.grasped
    assert result.manifest["counts"]["gave_up"] == 1
    assert result.manifest["sessions"][0]["end_reason"] == "gave_up"
