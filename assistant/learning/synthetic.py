"""Seeded synthetic command streams with habits: for tests, benchmarks and scale checks only.

The experiments run on recorded sessions (the seed corpus made by simulated users driving the
simulated arm); this module only makes *streams* with the structure the learner looks for, fast
and without the simulator: each user has stable habits (a rotation routine, an axis order with
run lengths, a grasp routine), sessions follow R -> T (with some M) -> G stages, and a small
share of commands is noise. It never drives the arm and its sessions are never mixed into a
corpus.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from assistant.config import Group
from assistant.language.types import PRIMITIVES

GROUPS: tuple[str, ...] = tuple(g.value for g in Group)
OBJECTS: tuple[str, ...] = ("spoon", "tweezers", "key", "clip")


@dataclass(frozen=True, slots=True)
class SyntheticSession:
    """One synthetic session: who, what, and the labelled commands."""

    user: str
    group: str
    object_name: str
    primitives: tuple[str, ...]
    stages: tuple[str, ...]


def _habits(rng: np.random.Generator, group: str) -> dict[str, object]:
    rotation = [str(c) for c in rng.choice(["TD", "RL", "RR", "TU"], size=int(rng.integers(1, 4)))]
    axes = [str(a) for a in rng.permutation(["F", str(rng.choice(["L", "R"])), "D"])]
    runs = {a: int(rng.integers(1, 4)) for a in axes}
    grasp = ["O", *([str(rng.choice(["D", "F"]))] * int(rng.integers(1, 3))), "C", "U"]
    noise = {"beginner": 0.15, "intermediate": 0.1, "advanced": 0.05}[group]
    extra = {"beginner": 2, "intermediate": 1, "advanced": 0}[group]
    return {
        "rotation": rotation,
        "axes": axes,
        "runs": runs,
        "grasp": grasp,
        "noise": noise,
        "extra": extra,
    }


def _session(rng: np.random.Generator, habits: dict) -> tuple[list[str], list[str]]:
    commands: list[str] = []
    stages: list[str] = []

    def say(command: str, stage: str) -> None:
        if rng.random() < habits["noise"]:
            command = str(rng.choice(PRIMITIVES))
        commands.append(command)
        stages.append(stage)

    for command in habits["rotation"]:
        say(command, "R")
    for axis in habits["axes"]:
        for _ in range(habits["runs"][axis] + int(rng.integers(0, 2 + habits["extra"]))):
            say(axis, "T")
        if rng.random() < 0.25:
            say(str(rng.choice(habits["rotation"])), "M")
            say(axis, "M")
    for _ in range(1 + int(rng.random() < 0.3)):
        for command in habits["grasp"]:
            say(command, "G")
    return commands, stages


def synthetic_sessions(
    n_users: int = 15, objects: tuple[str, ...] = OBJECTS, *, seed: int = 0
) -> list[SyntheticSession]:
    """Sessions for ``n_users`` users (groups in turn) on ``objects``, in user-then-object order."""
    rng = np.random.default_rng(seed)
    sessions = []
    for u in range(n_users):
        group = GROUPS[u % len(GROUPS)]
        habits = _habits(rng, group)
        for name in objects:
            commands, stages = _session(rng, habits)
            sessions.append(
                SyntheticSession(f"u{u + 1:02d}", group, name, tuple(commands), tuple(stages))
            )
    return sessions


def synthetic_stream(n_commands: int, *, seed: int = 0, users: int = 50) -> list[list[str]]:
    """At least ``n_commands`` commands as sessions of ``users`` habitual users, in turn."""
    rng = np.random.default_rng(seed)
    habits = [_habits(rng, GROUPS[u % len(GROUPS)]) for u in range(users)]
    sequences: list[list[str]] = []
    total = 0
    u = 0
    while total < n_commands:
        commands, _ = _session(rng, habits[u % users])
        sequences.append(commands)
        total += len(commands)
        u += 1
    return sequences


def write_sessions(folder: Path | str, *, n_users: int = 3, seed: int = 0) -> Path:
    """Write :func:`synthetic_sessions` as real session logs (``SessionWriter``) + a manifest.

    Every log says ``"simulated": true`` and the manifest says it is synthetic, so these files
    are never taken for recorded or seed-corpus sessions.
    """
    from assistant.sessions import SessionWriter

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    sessions = synthetic_sessions(n_users, seed=seed)
    for s in sessions:
        path = folder / f"{s.user}-{s.object_name}.jsonl"
        tick = itertools.count()
        with SessionWriter(path, clock=lambda tick=tick: float(next(tick))) as w:
            w.write(
                "session_start",
                session_id=path.stem,
                user=s.user,
                group=s.group,
                object=s.object_name,
                learner_mode="off",
                simulated=True,
                seed=seed,
                started_at=None,
            )
            for i, (p, stage) in enumerate(zip(s.primitives, s.stages, strict=True)):
                w.write(
                    "command",
                    index=i,
                    primitive=p,
                    magnitude="default",
                    factor=0.3,
                    ok=True,
                    reason=None,
                    stage=stage,
                    prediction=None,
                )
            w.write("session_end", reason="grasped", commands=len(s.primitives), grasped=True)
    users = sorted({(s.user, s.group) for s in sessions})
    manifest = {
        "simulated": True,
        "generator": "assistant.learning.synthetic",
        "seed": seed,
        "users": [{"user": u, "group": g} for u, g in users],
    }
    (folder / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n", "utf-8")
    return folder


def shell_like_stream(
    n_tokens: int, *, vocabulary: int = 1000, users: int = 50, seed: int = 0
) -> list[list[str]]:
    """A long command history of many users, shaped like public UNIX shell traces: one line each.

    Not real data (none ships with the project): a stand-in with the traits those traces are
    known for (Greenberg 1988; Davison & Hirsh 1998), to compare predictors at their scale.
    Command popularity is Zipfian over ``vocabulary`` tokens; each user uses a personal subset,
    has favourite successors for each command (first-order habits), recurring routines of 3..8
    commands (edit, compile, run, ...), works on one task at a time — a task changes some
    favourites and routines, and tasks change every few hundred commands (drift, which favours
    a predictor that forgets) — and types something unexpected now and then.

    Returns:
        ``users`` lines of about ``n_tokens / users`` tokens each (``c0``, ``c1``, ...).
    """
    rng = np.random.default_rng([seed, 19])
    ranks = np.arange(1, vocabulary + 1, dtype=float)
    popularity = 1.0 / ranks
    popularity /= popularity.sum()
    reach = 1.0 / np.sqrt(ranks)  # who uses a command at all: flatter than how often
    reach /= reach.sum()
    per_user = max(1, n_tokens // users)
    lines: list[list[str]] = []
    for _ in range(users):
        size = int(rng.integers(300, 700))
        own = rng.choice(vocabulary, size=min(size, vocabulary), replace=False, p=reach)
        weights = popularity[own] / popularity[own].sum()
        line: list[str] = []
        while len(line) < per_user:
            # a task: favourites and routines for the next few hundred commands
            favourites = {
                int(c): rng.choice(own, size=int(rng.integers(1, 4)), p=weights) for c in own
            }
            routines = [
                [int(c) for c in rng.choice(own, size=int(rng.integers(3, 9)), p=weights)]
                for _ in range(int(rng.integers(2, 6)))
            ]
            length = int(rng.integers(100, 600))
            current = int(rng.choice(own, p=weights))
            for _ in range(length):
                r = rng.random()
                if r < 0.15:
                    steps = routines[int(rng.integers(len(routines)))]
                elif r < 0.27:
                    steps = [int(rng.choice(own, p=weights))]
                else:
                    choices = favourites[current]
                    steps = [int(choices[min(int(rng.geometric(0.6)) - 1, len(choices) - 1)])]
                for c in steps:
                    line.append(f"c{c}")
                    current = c
        lines.append(line[:per_user])
    return lines
