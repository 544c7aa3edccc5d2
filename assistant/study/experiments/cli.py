"""``grasp-assistant experiment phase1|phase2``: the paper's experiments on any session folder.

Each writes a report folder (CSV of every number, PNG plots, ``summary.md`` beside the paper's
figures) and prints where; ``--json`` prints the figures instead.
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from pathlib import Path

from assistant.errors import ConfigError

_LOGGER = logging.getLogger(__name__)


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "experiment", help="run the paper's Phase I or Phase II experiment on sessions"
    )
    sub = parser.add_subparsers(dest="experiment", metavar="EXPERIMENT", required=True)
    for name, help_text in (
        ("phase1", "next-command prediction: offline vs online tables, four scenarios"),
        ("phase2", "grasping-stage accuracy per train/test window, unfiltered and filtered"),
    ):
        p = sub.add_parser(name, help=help_text, description=help_text)
        p.add_argument(
            "--sessions",
            type=Path,
            default=None,
            metavar="DIR",
            help="session logs (default: the seed corpus, recordings/corpus/)",
        )
        p.add_argument(
            "--out",
            type=Path,
            default=None,
            metavar="DIR",
            help=f"report folder (default: reports/{name})",
        )
        p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
        p.add_argument("--json", action="store_true", help="print the figures as JSON")
        if name == "phase2":
            p.add_argument(
                "--batches",
                type=int,
                default=10,
                help="random train/test batches (default 10, as the paper)",
            )
        p.set_defaults(func=_phase1 if name == "phase1" else _phase2)


def _folders(args: argparse.Namespace, name: str) -> tuple[Path, Path]:
    from assistant.paths import CORPUS_DIR, REPO_ROOT

    sessions = CORPUS_DIR if args.sessions is None else args.sessions
    out = REPO_ROOT / "reports" / name if args.out is None else args.out
    return sessions, out


def _phase1(args: argparse.Namespace) -> int:
    from assistant.learning import THRESHOLDS
    from assistant.study.experiments import phase1
    from assistant.study.experiments.study import load_study
    from assistant.study.experiments.summary import write_phase1

    sessions, out = _folders(args, "phase1")
    started = time.perf_counter()
    study = load_study(sessions)
    results = phase1.run_all(study, thresholds=THRESHOLDS)
    summary = write_phase1(out, study, results, THRESHOLDS)
    figures = phase1.figures(results)
    if args.json:
        print(json.dumps(figures))
        return 0
    print(
        f"phase 1 on {len(study)} sessions ({figures['patterns']} recurring patterns) "
        f"in {time.perf_counter() - started:.1f} s"
    )
    for r in figures["pooled"]:
        print(
            f"  {r['scenario']:<18} {r['group'] or 'all':<13} offline−online "
            f"{r['offline_net'] - r['online_net']:>+5d}  p={_p(r['p_value'])}"
        )
    print(f"report: {summary}")
    return 0


def _phase2(args: argparse.Namespace) -> int:
    from assistant.study.experiments import phase2
    from assistant.study.experiments.study import load_study
    from assistant.study.experiments.summary import write_phase2

    if args.batches < 1:
        raise ConfigError(f"expected at least 1 batch, actually: {args.batches!r}", key="--batches")
    sessions, out = _folders(args, "phase2")
    started = time.perf_counter()
    study = load_study(sessions)
    try:
        result = phase2.run_phase2(study, seed=args.seed, batches=args.batches)
    except ValueError as e:
        raise ConfigError(str(e), key="--sessions") from e
    summary = write_phase2(out, study, result, args.seed)
    if args.json:
        print(json.dumps(phase2.figures(result)))
        return 0
    print(
        f"phase 2 on {len(study)} sessions, {len(result.splits)} batches "
        f"in {time.perf_counter() - started:.1f} s"
    )
    for r in phase2.rows(result, ("unfiltered", "filtered")):
        if r["train_window"] == 3:
            kind = "filtered  " if r["filtered"] else "unfiltered"
            mean = "–" if r["mean"] is None else f"{100 * r['mean']:.1f} %"
            print(f"  train 3 test {r['test_window']} {kind} {mean}")
    print(f"report: {summary}")
    return 0


def _p(p: float | None) -> str:
    return "–" if p is None else f"{p:.2g}"
