"""Learner benchmarks: predict + update per command, building a table from 1 M commands, every
predictor on a shell-like trace of 1,000 distinct tokens, and both experiments over 5 seeds.

Targets (issue 5): predict + update median <= 20 us per command; the table from one million
commands in <= 10 s and <= 1 GB resident. Issue 19: every predictor <= 20 us per token (predict
+ update, mean) on 300,000 tokens of 1,000 distinct ones, the back-off predictor's top-1 above
IPAM's there, and both experiments over 5 seeds <= 2 minutes.

- Per command: the paper's predictor (offline, learning every command) on a synthetic habitual
  stream (``assistant.learning.synthetic``: 50 users, sessions of ~18 commands) after a
  200 000-command table; each ``predict()`` + ``observe()`` is timed on its own; median and p90.
  The back-off predictor and the whole intent engine (Phase I + naive Bayes stage) beside.
- Build: ``PatternTable().fit`` on 1 000 000 synthetic commands in a fresh subprocess, so its
  peak resident set size (``ru_maxrss``) is the build's own (the interpreter, numpy and the
  stream included).
- Vocabulary: ``synthetic.shell_like_stream`` (300 000 tokens, 1 000 distinct possible, 50
  users, one line each, one table carried across lines); each predictor's predict + observe
  timed per token (wall-clock mean and median) and as CPU time of the whole loop per token
  (``_cpu_us``: the machine's other processes inflate the wall-clock mean, not this), and its
  top-1; ``load_average_1min`` says how busy the machine was.
- Experiments: ``experiment phase1`` and ``phase2`` (10 batches, both readings) over 5 seeds
  (2010..2014) with their report folders, the corpora generated into ``.cache/corpora`` first
  if missing (``experiment_corpora_generated_s``, not counted in the experiments' figures).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import subprocess
import sys
import tempfile
import time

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


def time_vocabulary(quick: bool) -> dict[str, object]:
    from assistant.learning.predictors import make_predictor
    from assistant.learning.synthetic import shell_like_stream

    n = 30_000 if quick else 300_000
    trace = shell_like_stream(n, vocabulary=1000, users=50, seed=19)
    figures: dict[str, object] = {
        "vocabulary_tokens": sum(len(line) for line in trace),
        "vocabulary_distinct": len({t for line in trace for t in line}),
        "load_average_1min": os.getloadavg()[0],
    }
    clock = time.perf_counter_ns
    n_tokens = figures["vocabulary_tokens"]
    for name in ("paper", "backoff", "frequency", "ipam"):
        predictor = make_predictor(name, threshold=0.7 if name == "paper" else None)
        us = np.empty(n_tokens, dtype=float)
        right = i = 0
        cpu0 = time.thread_time()
        for line in trace:
            predictor.reset()
            for command in line:
                t0 = clock()
                guess = predictor.predict()
                predictor.observe(command)
                us[i] = clock() - t0
                i += 1
                right += guess is not None and guess.command == command
        cpu_s = time.thread_time() - cpu0
        us /= 1000.0
        # CPU time of the whole loop per token (clock reads included): what the machine's
        # other processes cannot inflate, unlike the wall-clock mean
        figures[f"vocabulary_{name}_cpu_us"] = cpu_s / n_tokens * 1e6
        figures[f"vocabulary_{name}_mean_us"] = float(us.mean())
        figures[f"vocabulary_{name}_median_us"] = float(np.median(us))
        if name != "paper":  # threshold-free: every guess counts, so right / tokens is top-1
            figures[f"vocabulary_{name}_top1"] = right / us.size
        del predictor
    return figures


def time_experiments(quick: bool) -> dict[str, object]:
    from assistant.study.experiments import cli
    from assistant.study.experiments.seeds import GeneratedCorpora, seed_list

    n_seeds = 2 if quick else 5
    t0 = time.perf_counter()
    source = GeneratedCorpora()
    for seed in seed_list(cli.FIRST_SEED, n_seeds):
        source.folder(seed)
    figures: dict[str, object] = {
        "experiment_seeds": n_seeds,
        "experiment_corpora_generated": len(source.generated),
        "experiment_corpora_generated_s": time.perf_counter() - t0,
    }
    with tempfile.TemporaryDirectory() as tmp:
        parser = argparse.ArgumentParser()
        cli.register(parser.add_subparsers())
        for name in ("phase1", "phase2"):
            argv = ["experiment", name, "--seeds", str(n_seeds), "--out", f"{tmp}/{name}"]
            args = parser.parse_args([*argv, "--json"])
            t0 = time.perf_counter()
            with contextlib.redirect_stdout(io.StringIO()):
                args.func(args)
            figures[f"experiment_{name}_{n_seeds}_seeds_seconds"] = time.perf_counter() - t0
    figures["experiment_both_seconds"] = (
        figures[f"experiment_phase1_{n_seeds}_seeds_seconds"]
        + figures[f"experiment_phase2_{n_seeds}_seeds_seconds"]
    )
    return figures


def run(quick: bool = False) -> dict[str, object]:
    figures: dict[str, object] = {}
    figures.update(time_predict_update(quick))
    figures.update(time_build(quick))
    figures.update(time_vocabulary(quick))
    figures.update(time_experiments(quick))
    return figures
