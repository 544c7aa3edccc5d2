"""Generating the seed corpus: wall time for 15 users x (comb practice + 4 objects).

Target (issue 4): the whole corpus in at most 60 s on the project machine. The run goes through
the real path (``generate_corpus``: simulated users, the assistant, the PyBullet arm, session
logs) into a temporary folder, so the committed corpus is not touched. ``--quick`` runs three
users (one per group) instead of fifteen.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from assistant.study.corpus import DEFAULT_SEED, generate_corpus, roster


def run(quick: bool = False) -> dict[str, object]:
    users = None
    if quick:
        firsts: dict[str, str] = {}
        for p in roster(DEFAULT_SEED):
            firsts.setdefault(p.group, p.user)
        users = sorted(firsts.values())
    with tempfile.TemporaryDirectory() as folder:
        started = time.perf_counter()
        result = generate_corpus(DEFAULT_SEED, Path(folder), users=users, backend="assistant")
        wall = time.perf_counter() - started
    counts = result.manifest["counts"]
    practice = sum(u["practice_commands"] or 0 for u in result.manifest["users"])
    executed = counts["commands"] + practice
    return {
        "users": counts["users"],
        "sessions_written": counts["sessions"],
        "sessions_run_incl_practice": counts["sessions"] + counts["users"],
        "commands_written": counts["commands"],
        "commands_run_incl_practice": executed,
        "generate_wall_s": round(wall, 2),
        "wall_ms_per_command": round(1000.0 * wall / max(executed, 1), 2),
        "target_wall_s": 60.0 if not quick else None,
        "grasped": counts["grasped"],
        "gave_up": counts["gave_up"],
        **{f"mean_commands_{g}": v for g, v in result.manifest["mean_commands_per_group"].items()},
    }
