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

from assistant.config import Group, object_names
from assistant.errors import SessionFormatError
from assistant.sessions import STAGES, Session, load_sessions

_LOGGER = logging.getLogger(__name__)

GROUP_NAMES: tuple[str, ...] = tuple(g.value for g in Group)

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
    sequences = [s.primitives for s in sessions]
    commands = sum(len(q) for q in sequences)
    grasped = sum(1 for s in sessions if s.grasped)
    patterns, patterns_by_length = count_patterns(sequences)
    objects = sorted({s.object_name for s in sessions}, key=_object_order)
    means, sds = _commands_per_group(sessions)
    stage_share, unlabelled = _stage_shares(sessions, commands)
    return CorpusStats(
        folder=folder,
        sessions=len(sessions),
        commands=commands,
        refused=sum(1 for s in sessions for c in s.commands if c.get("ok") is False),
        grasped=grasped,
        gave_up=len(sessions) - grasped,
        users=len({s.user for s in sessions}),
        patterns=patterns,
        patterns_by_length=patterns_by_length,
        mean_commands_per_group=means,
        sd_commands_per_group=sds,
        mean_commands_per_object=_commands_per_object(sessions, objects),
        commands_per_group_object=_commands_per_group_object(sessions, objects),
        stage_share=stage_share,
        unlabelled=unlabelled,
        primitive_share=_primitive_share(sequences, commands),
        simulated=_simulated(sessions),
    )


def _simulated(sessions: Sequence[Session]) -> bool | None:
    """Whether the sessions are of simulated users (True) or of people (False); None for a mix
    (or no sessions), where neither answer would be true."""
    flags = {bool(s.start.get("simulated")) for s in sessions}
    return flags.pop() if len(flags) == 1 else None


def _commands_per_group(
    sessions: Sequence[Session],
) -> tuple[dict[str, float | None], dict[str, float | None]]:
    """Mean and SD of the commands per session of every group, present or not (None), so the
    paper's three groups always line up beside its figures."""
    means: dict[str, float | None] = {}
    sds: dict[str, float | None] = {}
    for g in GROUP_NAMES:
        counts = [len(s.commands) for s in sessions if s.group == g]
        means[g] = _mean(counts)
        sds[g] = _sd(counts)
    return means, sds


def _commands_per_object(
    sessions: Sequence[Session], objects: Sequence[str]
) -> dict[str, float | None]:
    """Mean commands per session of each object, in ``objects``' order."""
    return {o: _mean([len(s.commands) for s in sessions if s.object_name == o]) for o in objects}


def _commands_per_group_object(
    sessions: Sequence[Session], objects: Sequence[str]
) -> dict[str, dict[str, float | None]]:
    """Mean commands per session of each group and object: the groups that have sessions (all
    three when none has a group), each over every object (None where it has no session)."""
    groups = [g for g in GROUP_NAMES if any(s.group == g for s in sessions)] or list(GROUP_NAMES)
    return {
        g: {
            o: _mean([len(s.commands) for s in sessions if s.group == g and s.object_name == o])
            for o in objects
        }
        for g in groups
    }


def _stage_shares(sessions: Sequence[Session], commands: int) -> tuple[dict[str, float], int]:
    """Each stage's share of the labelled commands, and how many of ``commands`` have no stage
    label (real sessions of people): unlabelled commands would dilute every share."""
    stages = Counter(st for s in sessions for st in s.stages)
    labelled = sum(n for st, n in stages.items() if st in STAGES)
    share = {st: round(stages.get(st, 0) / labelled, 4) if labelled else 0.0 for st in STAGES}
    return share, commands - labelled


def _primitive_share(sequences: Sequence[Sequence[str]], commands: int) -> dict[str, float]:
    """Each primitive's share of all ``commands``, the most said first."""
    primitives = Counter(p for q in sequences for p in q)
    ranked = sorted(primitives.items(), key=lambda kv: -kv[1])
    return {p: round(n / commands, 4) for p, n in ranked}


def _object_order(name: str) -> tuple[int, str]:
    order = object_names()
    return (order.index(name) if name in order else len(order), name)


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
