"""Corpus statistics beside the paper's: sessions, commands, per group and object, stages, patterns.

Works on any folder of session logs (the seed corpus or real sessions). Commands are every
``command`` event, refused ones included (the paper counts what users said; the learner reads
sessions the same way, ``assistant.learning.data``). Recurring patterns are counted with the
learner's own ``PatternTable`` (a run of 2..12 consecutive commands within one session that
occurs at least twice across the corpus), so this figure is the one Phase I learns from.
"""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from assistant.errors import SessionFormatError
from assistant.sessions import STAGES, Session, load_sessions

_LOGGER = logging.getLogger(__name__)

GROUP_NAMES: tuple[str, ...] = ("beginner", "intermediate", "advanced")

PAPER_FIGURES: dict[str, Any] = {
    "sessions": 60,
    "commands": 1052,
    "patterns": 616,
    "patterns_of_length_12": 3,
    "mean_commands_per_group": {"beginner": 20, "intermediate": 18, "advanced": 15},
    "users": 15,
}
"""Ralph & Moussa 2010, sections II and III-A (approximate per-group means: "about")."""


@dataclass(slots=True)
class CorpusStats:
    """Figures of one folder of sessions."""

    folder: str
    sessions: int = 0
    commands: int = 0
    refused: int = 0
    """Commands the arm refused (still said by the user, so still counted)."""
    grasped: int = 0
    gave_up: int = 0
    users: int = 0
    patterns: int = 0
    patterns_by_length: dict[int, int] = field(default_factory=dict)
    mean_commands_per_group: dict[str, float | None] = field(default_factory=dict)
    sd_commands_per_group: dict[str, float | None] = field(default_factory=dict)
    mean_commands_per_object: dict[str, float | None] = field(default_factory=dict)
    commands_per_group_object: dict[str, dict[str, float | None]] = field(default_factory=dict)
    stage_share: dict[str, float] = field(default_factory=dict)
    unlabelled: int = 0
    """Commands without a stage label (real sessions of people)."""
    primitive_share: dict[str, float] = field(default_factory=dict)
    simulated: bool | None = None

    def to_dict(self) -> dict[str, Any]:
        return {
            "folder": self.folder,
            "sessions": self.sessions,
            "commands": self.commands,
            "refused": self.refused,
            "grasped": self.grasped,
            "gave_up": self.gave_up,
            "users": self.users,
            "patterns": self.patterns,
            "patterns_by_length": {str(k): v for k, v in sorted(self.patterns_by_length.items())},
            "mean_commands_per_group": self.mean_commands_per_group,
            "sd_commands_per_group": self.sd_commands_per_group,
            "mean_commands_per_object": self.mean_commands_per_object,
            "commands_per_group_object": self.commands_per_group_object,
            "stage_share": self.stage_share,
            "unlabelled": self.unlabelled,
            "primitive_share": self.primitive_share,
            "simulated": self.simulated,
            "paper": PAPER_FIGURES,
        }


def _mean(values: Sequence[int]) -> float | None:
    return round(float(np.mean(values)), 3) if values else None


def _sd(values: Sequence[int]) -> float | None:
    return round(float(np.std(values, ddof=1)), 3) if len(values) > 1 else None


def count_patterns(sequences: Sequence[Sequence[str]]) -> tuple[int, dict[int, int]]:
    """Recurring patterns of length 2..12 (total and per length), with the learner's table."""
    from assistant.learning.patterns import PatternTable

    total = PatternTable(min_length=2, max_length=12, min_count=2).fit(sequences).n_patterns_
    by_length = {}
    for length in range(2, 13):
        table = PatternTable(min_length=length, max_length=length, min_count=2).fit(sequences)
        by_length[length] = table.n_patterns_
    return total, by_length


def compute_stats(sessions: Sequence[Session], folder: str = "") -> CorpusStats:
    """Every figure of ``corpus stats`` for already loaded sessions."""
    stats = CorpusStats(folder=folder)
    stats.sessions = len(sessions)
    sequences = [s.primitives for s in sessions]
    stats.commands = sum(len(q) for q in sequences)
    stats.refused = sum(1 for s in sessions for c in s.commands if c.get("ok") is False)
    stats.grasped = sum(1 for s in sessions if s.grasped)
    stats.gave_up = stats.sessions - stats.grasped
    stats.users = len({s.user for s in sessions})
    flags = {bool(s.start.get("simulated")) for s in sessions}
    stats.simulated = flags.pop() if len(flags) == 1 else None
    stats.patterns, stats.patterns_by_length = count_patterns(sequences)

    groups = [g for g in GROUP_NAMES if any(s.group == g for s in sessions)] or list(GROUP_NAMES)
    objects = sorted({s.object_name for s in sessions}, key=_object_order)
    for g in GROUP_NAMES:
        counts = [len(s.commands) for s in sessions if s.group == g]
        stats.mean_commands_per_group[g] = _mean(counts)
        stats.sd_commands_per_group[g] = _sd(counts)
    for o in objects:
        stats.mean_commands_per_object[o] = _mean(
            [len(s.commands) for s in sessions if s.object_name == o]
        )
    for g in groups:
        stats.commands_per_group_object[g] = {
            o: _mean([len(s.commands) for s in sessions if s.group == g and s.object_name == o])
            for o in objects
        }

    stages = Counter(st for s in sessions for st in s.stages)
    labelled = sum(n for st, n in stages.items() if st in STAGES)
    stats.unlabelled = stats.commands - labelled
    stats.stage_share = {
        st: round(stages.get(st, 0) / labelled, 4) if labelled else 0.0 for st in STAGES
    }
    primitives = Counter(p for q in sequences for p in q)
    ranked = sorted(primitives.items(), key=lambda kv: -kv[1])
    stats.primitive_share = {p: round(n / stats.commands, 4) for p, n in ranked}
    return stats


_ORDER = ("comb", "spoon", "tweezers", "key", "clip")


def _object_order(name: str) -> tuple[int, str]:
    return (_ORDER.index(name) if name in _ORDER else len(_ORDER), name)


def corpus_stats(folder: Path | str) -> CorpusStats:
    """Load every session log under ``folder`` and compute its figures.

    Raises:
        SessionFormatError: ``folder`` does not exist or holds no session logs.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise SessionFormatError(f"{str(folder)!r} is not a folder of session logs")
    sessions = load_sessions([folder])
    if not sessions:
        raise SessionFormatError(f"{str(folder)!r} holds no session logs (*.jsonl)")
    return compute_stats(sessions, folder=folder.as_posix())
