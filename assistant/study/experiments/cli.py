"""``grasp-assistant experiment phase1|phase2|study``: the paper's experiments.

``phase1`` and ``phase2`` run on any session folder; ``study`` runs the usability study (IV-B)
with simulated users in three learner conditions, or analyses recorded sessions (``--sessions``).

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

from assistant import arguments
from assistant.errors import ConfigError
from assistant.study.experiments import _study_cli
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
            type=arguments.seed,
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
    _register_study(sub)


def _register_study(sub: argparse._SubParsersAction) -> None:
    from assistant.study.assumptions import ASSUMPTION_NAMES
    from assistant.study.experiments.usability import CONDITIONS, LEARNER_SETTINGS
    from assistant.study.experiments.usability import DEFAULT_SEEDS as STUDY_SEEDS

    text = (
        "the usability study (IV-B): simulated users grasp objects 2..5 with the learner off, "
        "on, and on with orientation prediction; times from the session time model"
    )
    p = sub.add_parser("study", help=text, description=text)
    p.add_argument(
        "--sessions",
        type=Path,
        default=None,
        metavar="DIR",
        help="analyse these recorded sessions instead (their learner setting from the log)",
    )
    p.add_argument(
        "--seed",
        type=arguments.seed,
        default=STUDY_SEEDS[0],
        metavar="S",
        help="the first roster of simulated users (default %(default)s)",
    )
    p.add_argument(
        "--seeds",
        type=int,
        default=len(STUDY_SEEDS),
        metavar="N",
        help="how many rosters, seeds S..S+N-1 (default %(default)s; the spread across them is "
        "reported)",
    )
    p.add_argument("--users", default=None, help="only these users of each roster (u01,u02,...)")
    p.add_argument(
        "--conditions",
        default=",".join(CONDITIONS),
        help=f"comma-separated, from {','.join(CONDITIONS)} (off always runs)",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="report folder (default: reports/study)",
    )
    p.add_argument(
        "--keep-sessions",
        type=Path,
        default=None,
        metavar="DIR",
        help="also keep the simulated session logs in DIR",
    )
    p.add_argument(
        "--jobs",
        type=arguments.positive,
        default=None,
        help="processes sharing the work (default: the CPUs)",
    )
    p.add_argument(
        "--unfiltered",
        action="store_true",
        help="the learner's 'unfiltered' settings: Phase II classifies after every command (test "
        "window 3, p >= 0.7), not only after one Phase I predicted (a sensitivity check)",
    )
    p.add_argument(
        "--learner-settings",
        choices=LEARNER_SETTINGS,
        default=None,
        help="the learner's settings (default personal, run's default: the person's own "
        "history first and the early move to their own grasp; paper: the paper's; "
        "--unfiltered is unfiltered; confident reads the paper's filter as passing every "
        "command Phase I predicted with p > 0.7, right or wrong)",
    )
    p.add_argument(
        "--repetitions",
        type=arguments.positive,
        default=3,
        metavar="K",
        help="each simulated user grasps each object K times, in turn (default %(default)s)",
    )
    p.add_argument(
        "--announce",
        choices=("shown", "spoken"),
        default=None,
        help="time model: the announcement is read during the move (shown, this assistant, "
        "the registered default) or said before it (spoken, the paper's operator)",
    )
    p.add_argument(
        "--assume",
        default=None,
        metavar="NAMES",
        help=f"run with these unmeasured assumptions at their least favourable value "
        f"(comma-separated, from {','.join(ASSUMPTION_NAMES)}; docs/study.md)",
    )
    p.add_argument(
        "--no-conservative",
        action="store_true",
        help="skip the conservative run (every assumption least favourable, a look after each "
        "autonomous move; its own sessions, of off and auto_orient)",
    )
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    p.set_defaults(func=_study)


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


def _study(args: argparse.Namespace) -> int:
    from assistant.study.experiments import usability_stats
    from assistant.study.experiments.usability_report import write_report

    out = _folders(args, "study")
    conservative = None
    if args.sessions is not None:
        result, source = _study_cli.recorded_study(args)
    else:
        result, conservative, source = _study_cli.simulated_study(args)
    summary = write_report(out, result, source, conservative)
    if args.json:
        print(json.dumps(usability_stats.json_figures(result, conservative)))
        return 0
    _study_cli.print_study(result, source, conservative)
    print(f"report: {summary}")
    return 0
