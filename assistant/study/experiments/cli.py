"""``grasp-assistant experiment phase1|phase2``: the paper's experiments on any session folder.

Each runs over ``--seeds N`` corpora (seeds S..S+N-1, default 2010..2014; see
``assistant.study.experiments.seeds``) and writes a report folder: ``summary.md`` (which of the
paper's findings reproduce, on how many seeds, each figure's mean and 95 % interval), CSVs, and
each seed's full report (CSVs, PNG plots, its own ``summary.md``) under ``seed-<S>/``; it prints
the findings and where the report is; ``--json`` prints the figures instead.
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from pathlib import Path
from typing import TYPE_CHECKING

from assistant.errors import ConfigError
from assistant.study.experiments.seeds import DEFAULT_SEEDS

if TYPE_CHECKING:
    from assistant.study.experiments.seeds import CorpusSource

_LOGGER = logging.getLogger(__name__)

FIRST_SEED = 2010
"""The first corpus seed: the committed corpus's (``assistant.study.corpus.DEFAULT_SEED``)."""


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
            help="session logs (default: the simulated corpus of each seed; seed 2010's is "
            "recordings/corpus/)",
        )
        p.add_argument(
            "--out",
            type=Path,
            default=None,
            metavar="DIR",
            help=f"report folder (default: reports/{name})",
        )
        p.add_argument(
            "--seed",
            type=int,
            default=None,
            metavar="S",
            help=f"the first corpus seed (default {FIRST_SEED}, the committed corpus): corpora "
            "S..S+N-1 are generated once into .cache/corpora/ and reused; with --sessions, "
            + (
                "phase 1 runs once on the folder"
                if name == "phase1"
                else "the seeds of the random batches"
            ),
        )
        p.add_argument(
            "--seeds",
            type=int,
            default=DEFAULT_SEEDS,
            metavar="N",
            help=f"how many seeds (default {DEFAULT_SEEDS}); the summary gives each figure's "
            "mean and 95%% interval across them and how many agree with the paper",
        )
        p.add_argument("--json", action="store_true", help="print the figures as JSON")
        if name == "phase2":
            p.add_argument(
                "--batches",
                type=int,
                default=10,
                help="random train/test batches per seed (default 10, as the paper)",
            )
        p.set_defaults(func=_phase1 if name == "phase1" else _phase2)


def _folders(args: argparse.Namespace, name: str) -> Path:
    from assistant.paths import REPO_ROOT

    return REPO_ROOT / "reports" / name if args.out is None else args.out


def _corpora() -> CorpusSource:
    """The corpora of the simulated users by seed (committed, else generated and cached)."""
    from assistant.study.experiments.seeds import GeneratedCorpora

    return GeneratedCorpora()


def _source_and_seeds(args: argparse.Namespace, *, fixed_runs_once: bool):
    from assistant.study.experiments.seeds import FixedFolder, seed_list

    if args.seeds < 1:
        raise ConfigError(f"expected at least 1 seed, actually: {args.seeds!r}", key="--seeds")
    first = FIRST_SEED if args.seed is None else args.seed
    if args.sessions is not None:
        n = 1 if fixed_runs_once else args.seeds
        return FixedFolder(args.sessions), seed_list(first, n)
    return _corpora(), seed_list(first, args.seeds)


def _phase1(args: argparse.Namespace) -> int:
    from assistant.learning import THRESHOLDS
    from assistant.study.experiments.across import run_phase1_seeds

    out = _folders(args, "phase1")
    source, seeds = _source_and_seeds(args, fixed_runs_once=True)
    started = time.perf_counter()
    result = run_phase1_seeds(source, seeds, out, thresholds=THRESHOLDS)
    if args.json:
        print(json.dumps(_json(result)))
        return 0
    where = (
        f"{args.sessions} (one folder: phase 1 runs once)"
        if args.sessions is not None
        else f"{len(seeds)} corpus seed(s) {_seeds(seeds)}"
    )
    print(f"phase 1 on {where} in {time.perf_counter() - started:.1f} s")
    _print_findings(result.findings[""])
    print(f"report: {result.summary}")
    return 0


def _phase2(args: argparse.Namespace) -> int:
    from assistant.study.experiments.across import READING_TITLES, run_phase2_seeds

    if args.batches < 1:
        raise ConfigError(f"expected at least 1 batch, actually: {args.batches!r}", key="--batches")
    out = _folders(args, "phase2")
    source, seeds = _source_and_seeds(args, fixed_runs_once=False)
    started = time.perf_counter()
    try:
        result = run_phase2_seeds(source, seeds, out, batches=args.batches)
    except ValueError as e:
        raise ConfigError(str(e), key="--sessions") from e
    if args.json:
        print(json.dumps(_json(result)))
        return 0
    print(
        f"phase 2 on {len(seeds)} seed(s) {_seeds(seeds)}, {args.batches} batches each, "
        f"in {time.perf_counter() - started:.1f} s"
    )
    for reading, rows in result.findings.items():
        print(f" {READING_TITLES[reading]}:")
        _print_findings(rows)
    print(f"report: {result.summary}")
    return 0


def _json(result) -> dict:
    return {
        "experiment": result.experiment,
        "seeds": result.seeds,
        "findings": result.findings,
        "across_seeds": result.across,
        "per_seed": result.per_seed,
    }


def _print_findings(rows) -> None:
    for r in rows:
        mean = "–" if r["mean"] is None else f"{r['mean']:+.3f}"
        print(f"  {r['agree']}/{r['measured']} {r['verdict']:<18} {mean:>7}  {r['paper']}")


def _seeds(seeds) -> str:
    return f"{seeds[0]}" if len(seeds) == 1 else f"{seeds[0]}..{seeds[-1]}"


def _p(p: float | None) -> str:
    return "–" if p is None else f"{p:.2g}"
