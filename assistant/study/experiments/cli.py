"""``grasp-assistant experiment phase1|phase2|study``: the paper's experiments.

``phase1`` and ``phase2`` run on any session folder; ``study`` runs the usability study (IV-B)
with simulated users in three learner conditions, or analyses recorded sessions (``--sessions``).

Each writes a report folder (CSV of every number, PNG plots, ``summary.md`` beside the paper's
figures) and prints where; ``--json`` prints the figures instead.
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from pathlib import Path

from assistant.errors import ConfigError, SessionFormatError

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
    _register_study(sub)


def _register_study(sub: argparse._SubParsersAction) -> None:
    from assistant.study.experiments.usability import CONDITIONS, DEFAULT_SEEDS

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
        "--seeds",
        default=",".join(str(s) for s in DEFAULT_SEEDS),
        help="rosters of simulated users, comma-separated (default %(default)s)",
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
        "--jobs", type=int, default=None, help="processes sharing the work (default: the CPUs)"
    )
    p.add_argument(
        "--unfiltered",
        action="store_true",
        help="Phase II classifies after every command, not only after one Phase I predicted "
        "(a sensitivity check beyond the paper)",
    )
    p.add_argument(
        "--announce",
        choices=("shown", "spoken"),
        default="shown",
        help="time model: the announcement is read during the move (shown, this assistant) or "
        "said before it (spoken, the paper's operator)",
    )
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    p.set_defaults(func=_study)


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


def _ints(value: str, key: str) -> list[int]:
    try:
        return [int(v) for v in value.split(",") if v.strip()]
    except ValueError:
        raise ConfigError(
            f"expected comma-separated integers, actually: {value!r}", key=key
        ) from None


def _study(args: argparse.Namespace) -> int:
    from assistant.paths import REPO_ROOT
    from assistant.study.experiments import usability, usability_stats
    from assistant.study.experiments.usability_report import write_report

    out = REPO_ROOT / "reports" / "study" if args.out is None else args.out
    if args.sessions is not None:
        try:
            runs = usability.runs_of(args.sessions, announce=args.announce)
        except SessionFormatError as e:
            raise ConfigError(str(e), key="--sessions") from e
        seeds = sorted({r.seed for r in runs if r.seed is not None})
        result = usability.StudyResult(runs=runs, seeds=seeds, folder=args.sessions.as_posix())
        source = args.sessions.as_posix()
    else:
        seeds = _ints(args.seeds, "--seeds")
        if not seeds:
            raise ConfigError("expected at least one seed", key="--seeds")
        conditions = [c.strip() for c in args.conditions.split(",") if c.strip()]
        unknown = [c for c in conditions if c not in usability.CONDITIONS]
        if unknown:
            raise ConfigError(
                f"unknown conditions {unknown!r}; choose from {','.join(usability.CONDITIONS)}",
                key="--conditions",
            )
        users = None if args.users is None else [u.strip() for u in args.users.split(",")]
        try:
            result = usability.run_study(
                seeds,
                users=users,
                conditions=conditions,
                out=args.keep_sessions,
                jobs=args.jobs,
                announce=args.announce,
                filtered=not args.unfiltered,
            )
        except ValueError as e:
            raise ConfigError(str(e), key="--users") from e
        phase2 = "unfiltered" if args.unfiltered else "filtered"
        source = f"simulated (seeds {','.join(map(str, seeds))}; Phase II {phase2})"
    summary = write_report(out, result, source)
    if args.json:
        print(json.dumps(usability_stats.json_figures(result)))
        return 0
    figures = usability_stats.figures(result)
    print(f"usability study: {len(result.runs)} runs, {source}, in {result.wall_s:.1f} s")
    for c, v in figures["conditions"].items():
        print(
            f"  {c:<12} {v['runs']:>4} runs, {v['grasped']:>4} grasped, "
            f"{_num(v['mean_commands'])} commands, {_num(v['mean_time_s'])} s, "
            f"first trigger {_num(v['first_trigger_median'])}"
        )
    print(
        f"  time reduction {_pct(figures['time_reduction'])} (paper 38 %), commands "
        f"{_pct(figures['command_reduction'])} (paper: about the same); with orientation "
        f"{_pct(figures['time_reduction_orient'])} / {_pct(figures['command_reduction_orient'])}"
    )
    print(f"  p time {_p(figures['p_time'])}, p commands {_p(figures['p_commands'])}")
    print(f"report: {summary}")
    return 0


def _num(value: float | None) -> str:
    return "–" if value is None else f"{value:.1f}"


def _pct(value: float | None) -> str:
    return "–" if value is None else f"{100 * value:.1f} %"
