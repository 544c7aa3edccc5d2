"""Cold start to the first prompt of ``grasp-assistant run --typed`` (target ≤ 2 s).

Starts the real console script in a fresh process, as a user would, and times from the spawn to
the moment the first status line (the prompt's "gripper at ...") reaches its standard output:
imports, the grammar, the PyBullet scene and the arm's reset are all inside that figure.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _one_start(script: Path, home: Path) -> float:
    started = time.perf_counter()
    proc = subprocess.Popen(
        [str(script), "run", "--typed", "--object", "spoon", "--user", "bench", "--no-record"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        cwd=home,
        env={**os.environ, "COLUMNS": "200"},
    )
    assert proc.stdout is not None and proc.stdin is not None
    elapsed = float("nan")
    for raw in proc.stdout:
        if b"gripper at" in raw:
            elapsed = time.perf_counter() - started
            break
    proc.stdin.write(b"quit\n")
    proc.stdin.close()
    proc.wait(timeout=60)
    return elapsed


def run(quick: bool = False) -> dict[str, object]:
    script = Path(sys.executable).with_name("grasp-assistant")
    repeats = 3 if quick else 7
    with tempfile.TemporaryDirectory() as home:
        # The first launch may read the wheels' files from disk; later ones find them cached.
        first = _one_start(script, Path(home))
        times = [_one_start(script, Path(home)) for _ in range(repeats)]
    return {
        "first_start_to_prompt_s": first,
        "cold_start_to_prompt_median_s": statistics.median(times),
        "cold_start_to_prompt_max_s": max(times),
        "runs": repeats,
        "target_s": 2.0,
    }
