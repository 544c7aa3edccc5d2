"""Learner benchmarks: predict + update per command, building a table from 1 M commands, and
both experiments end to end on the seed corpus.

Targets (issue 5): predict + update median <= 20 us per command; the table from one million
commands in <= 10 s and <= 1 GB resident; each experiment on the seed corpus <= 2 minutes.

- Per command: the paper's predictor (offline, learning every command) on a synthetic habitual
  stream (``assistant.learning.synthetic``: 50 users, sessions of ~18 commands) after a
  200 000-command table; each ``predict()`` + ``observe()`` is timed on its own; median and p90.
  The back-off predictor and the whole intent engine (Phase I + naive Bayes stage) beside.
- Build: ``PatternTable().fit`` on 1 000 000 synthetic commands in a fresh subprocess, so its
  peak resident set size (``ru_maxrss``) is the build's own (the interpreter, numpy and the
  stream included).
- Experiments: ``experiment phase1`` and ``phase2`` (10 batches) with their report folders, on
  ``recordings/corpus/`` when it holds sessions, else on a synthetic 60-session folder (the
  figure names then say ``synthetic``).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

_BUILD_SCRIPT = """
import json, resource, sys, time
from assistant.learning.synthetic import synthetic_stream
from assistant.learning.patterns import PatternTable
n = int(sys.argv[1])
stream = synthetic_stream(n, seed=11)
t0 = time.perf_counter()
table = PatternTable().fit(stream)
seconds = time.perf_counter() - t0
rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"seconds": seconds, "rss_mb": rss_mb, "commands": table.n_commands_,
                  "patterns": table.n_patterns_}))
"""


def _per_command_us(predictor, sequences) -> np.ndarray:
    clock = time.perf_counter_ns
    out = []
    for sequence in sequences:
        predictor.reset()
        for command in sequence:
            t0 = clock()
            predictor.predict()
            predictor.observe(command)
            out.append(clock() - t0)
    return np.asarray(out, dtype=float) / 1000.0


def time_predict_update(quick: bool) -> dict[str, object]:
    from assistant.learning import BackoffPredictor, IntentEngine, PaperPredictor, PatternTable
    from assistant.learning.stages import StageClassifier
    from assistant.learning.synthetic import synthetic_sessions, synthetic_stream

    history = synthetic_stream(20_000 if quick else 200_000, seed=1)
    live = synthetic_stream(5_000 if quick else 50_000, seed=2)
    figures: dict[str, object] = {"predict_update_commands": sum(len(s) for s in live)}
    for name, cls in (("paper", PaperPredictor), ("backoff", BackoffPredictor)):
        predictor = cls(PatternTable().fit(history), threshold=0.7)
        us = _per_command_us(predictor, live)
        figures[f"{name}_predict_update_median_us"] = float(np.median(us))
        figures[f"{name}_predict_update_p90_us"] = float(np.percentile(us, 90))
    labelled = [(s.primitives, s.stages) for s in synthetic_sessions(15, seed=3)]
    engine = IntentEngine(PatternTable().fit(history), StageClassifier().fit(labelled))
    clock = time.perf_counter_ns
    us = []
    for sequence in live[: len(live) // 5]:
        engine.reset()
        for command in sequence:
            t0 = clock()
            engine.observe(command)
            us.append((clock() - t0) / 1000.0)
    figures["intent_observe_median_us"] = float(np.median(us))
    return figures


def time_build(quick: bool) -> dict[str, object]:
    n = 100_000 if quick else 1_000_000
    done = subprocess.run(
        [sys.executable, "-c", _BUILD_SCRIPT, str(n)],
        capture_output=True,
        text=True,
        check=True,
    )
    build = json.loads(done.stdout.strip().splitlines()[-1])
    tag = "100k" if quick else "1m"
    return {
        f"build_{tag}_commands": build["commands"],
        f"build_{tag}_seconds": build["seconds"],
        f"build_{tag}_peak_rss_mb": build["rss_mb"],
        f"build_{tag}_patterns": build["patterns"],
    }


def time_experiments(quick: bool) -> dict[str, object]:
    from assistant.paths import CORPUS_DIR
    from assistant.study.experiments import cli

    with tempfile.TemporaryDirectory() as tmp:
        folder = CORPUS_DIR
        tag = "corpus"
        if not any(CORPUS_DIR.glob("*.jsonl")):
            from assistant.learning.synthetic import write_sessions

            folder = write_sessions(Path(tmp) / "sessions", n_users=15, seed=0)
            tag = "synthetic"
        parser = argparse.ArgumentParser()
        cli.register(parser.add_subparsers())
        figures: dict[str, object] = {}
        for name in ("phase1", "phase2"):
            argv = ["experiment", name, "--sessions", str(folder), "--out", f"{tmp}/{name}"]
            if name == "phase2" and quick:
                argv += ["--batches", "2"]
            args = parser.parse_args([*argv, "--json"])
            t0 = time.perf_counter()
            with contextlib.redirect_stdout(io.StringIO()):
                args.func(args)
            figures[f"experiment_{name}_{tag}_seconds"] = time.perf_counter() - t0
    return figures


def run(quick: bool = False) -> dict[str, object]:
    figures: dict[str, object] = {}
    figures.update(time_predict_update(quick))
    figures.update(time_build(quick))
    figures.update(time_experiments(quick))
    return figures
