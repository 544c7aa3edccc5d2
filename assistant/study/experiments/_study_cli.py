"""The steps of ``grasp-assistant experiment study``: read its options, get the study's runs
(recorded or simulated), print its headline figures.

``cli._study`` drives them; they live apart to keep ``cli`` to the commands themselves.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from assistant.errors import ConfigError, SessionFormatError
from assistant.study.experiments.runs import StudyResult, runs_of

if TYPE_CHECKING:
    from assistant.study.experiments.usability import StudyPlan


def recorded_study(args: argparse.Namespace) -> tuple[StudyResult, str]:
    """``--sessions``: the study's runs as the recorded logs tell them, and where they are from.

    Raises:
        ConfigError: a log is broken, or the folder holds only practice sessions.
    """
    try:
        runs = runs_of(args.sessions, announce=args.announce)
    except SessionFormatError as e:
        raise ConfigError(str(e), key="--sessions") from e
    if not runs:
        from assistant.study.experiments.study import PRACTICE_OBJECTS

        raise ConfigError(
            f"{args.sessions.as_posix()!r} holds only sessions of the practice object "
            f"({', '.join(PRACTICE_OBJECTS)}); the study counts the other objects",
            key="--sessions",
        )
    seeds = sorted({r.seed for r in runs if r.seed is not None})
    result = StudyResult(runs=runs, seeds=seeds, folder=args.sessions.as_posix())
    return result, args.sessions.as_posix()


def simulated_study(args: argparse.Namespace) -> tuple[StudyResult, StudyResult | None, str]:
    """Run the simulated rosters: the study, its conservative run (None when not run), and a
    line saying what was run.

    Raises:
        ConfigError: an option is out of range, unknown or contradicts another.
    """
    from assistant.study.experiments import usability

    if args.seeds < 1:
        raise ConfigError(f"expected at least 1 seed, actually: {args.seeds!r}", key="--seeds")
    seeds = list(range(args.seed, args.seed + args.seeds))
    conditions = _conditions(args.conditions)
    users = None if args.users is None else [u.strip() for u in args.users.split(",")]
    settings = _learner_settings(args)
    plans = _study_plans(args, conditions)
    options = {"users": users, "jobs": args.jobs, "settings": settings,
               "repetitions": args.repetitions}  # fmt: skip
    try:
        result, *rest = usability.run_studies(seeds, plans, **options)
        conservative = rest[0] if rest else None
    except ValueError as e:
        raise ConfigError(str(e), key="--users") from e
    source = (
        f"simulated (seeds {','.join(map(str, seeds))}; learner settings {settings}; "
        f"{args.repetitions} repetition{'s' if args.repetitions != 1 else ''})"
    )
    return result, conservative, source


def _conditions(text: str) -> list[str]:
    """``--conditions``: the learner conditions named, in the order given."""
    from assistant.study.experiments.usability import CONDITIONS

    conditions = [c.strip() for c in text.split(",") if c.strip()]
    unknown = [c for c in conditions if c not in CONDITIONS]
    if unknown:
        raise ConfigError(
            f"unknown conditions {unknown!r}; choose from {','.join(CONDITIONS)}",
            key="--conditions",
        )
    return conditions


def _learner_settings(args: argparse.Namespace) -> str:
    """``--learner-settings``, defaulting to ``unfiltered`` with ``--unfiltered`` (which no
    other setting may contradict), else ``personal``."""
    settings = args.learner_settings or ("unfiltered" if args.unfiltered else "personal")
    if args.unfiltered and settings != "unfiltered":
        raise ConfigError(
            f"--unfiltered contradicts --learner-settings {settings}", key="--unfiltered"
        )
    return settings


def _study_plans(args: argparse.Namespace, conditions: list[str]) -> list[StudyPlan]:
    """The registered study with ``--assume`` and ``--announce`` applied, and, unless
    ``--no-conservative``, the conservative run beside it (only worth running when the
    orientation condition is)."""
    from dataclasses import replace

    from assistant.study.assumptions import CONSERVATIVE
    from assistant.study.experiments import usability

    assumptions = _assumptions(args.assume)
    if args.announce is not None:
        assumptions = replace(assumptions, announce=args.announce)
    plans = [usability.StudyPlan(assumptions, conditions, args.keep_sessions)]
    if not args.no_conservative and "auto_orient" in conditions:
        keep = None if args.keep_sessions is None else args.keep_sessions / "conservative"
        plans.append(usability.StudyPlan(CONSERVATIVE, ("off", "auto_orient"), keep))
    return plans


def print_study(result: StudyResult, source: str, conservative: StudyResult | None) -> None:
    """Print the study's headline figures: per condition, the reductions and their tests, the
    per-user pairing, the curve over repetitions and the conservative run."""
    from assistant.study.experiments import usability_stats

    figures = usability_stats.figures(result)
    print(f"usability study: {len(result.runs)} runs, {source}, in {result.wall_s:.1f} s")
    for c, v in figures["conditions"].items():
        print(_condition_line(c, v, figures["command_reduction_ceiling"]))
    print(
        f"  time reduction {_pct(figures['time_reduction'])} (paper 38 %), commands "
        f"{_pct(figures['command_reduction'])} (paper: about the same); with orientation "
        f"{_pct(figures['time_reduction_orient'])} / {_pct(figures['command_reduction_orient'])}"
    )
    print(f"  p time {_p(figures['p_time'])}, p commands {_p(figures['p_commands'])}")
    users = figures["per_user"]["auto"]
    if users["users"]:
        print(f"  paired by user ({users['users']}): p time {_p(users['p_time'])}, "
              f"p commands {_p(users['p_commands'])}")  # fmt: skip
    reps = figures["repetitions"]
    if len(reps) > 1:
        curve = ", ".join(
            f"{_num(r['conditions'].get('auto_orient', {}).get('mean_commands'))}" for r in reps
        )
        print(f"  with orientation, commands by repetition: {curve}")
    if conservative is not None:
        low = usability_stats.json_figures(conservative)
        print(f"  conservative: time {_pct(low['time_reduction_orient'])}, commands "
              f"{_pct(low['command_reduction_orient'])} (with orientation)")  # fmt: skip


def _condition_line(condition: str, v: dict[str, Any], ceiling: dict[str, Any]) -> str:
    """One condition's line: runs, grasps, mean commands and time, the first trigger, and for a
    learner condition how often it moved the arm and the most it could save."""
    moved = ""
    if condition != "off":
        moved = (f", moved the arm in {v['triggered_runs']} runs (ceiling "
                 f"{_pct(ceiling[condition])} fewer commands)")  # fmt: skip
    return (
        f"  {condition:<12} {v['runs']:>4} runs, {v['grasped']:>4} grasped, "
        f"{_num(v['mean_commands'])} commands, {_num(v['mean_time_s'])} s, "
        f"first trigger {_num(v['first_trigger_median'])}{moved}"
    )


def _assumptions(names: str | None) -> Any:
    """``--assume``: the registered assumptions with these at their conservative values."""
    from dataclasses import replace

    from assistant.study.assumptions import ASSUMPTION_NAMES, CONSERVATIVE, DEFAULT

    chosen = [] if names is None else [n.strip() for n in names.split(",") if n.strip()]
    unknown = [n for n in chosen if n not in ASSUMPTION_NAMES]
    if unknown:
        raise ConfigError(
            f"unknown assumptions {unknown!r}; choose from {','.join(ASSUMPTION_NAMES)}",
            key="--assume",
        )
    if any(n.startswith("jitter") for n in chosen):
        chosen += ["jitter_m", "jitter_deg"]
    return replace(DEFAULT, **{n: getattr(CONSERVATIVE, n) for n in set(chosen)})


def _num(value: float | None) -> str:
    return "–" if value is None else f"{value:.1f}"


def _pct(value: float | None) -> str:
    return "–" if value is None else f"{100 * value:.1f} %"


def _p(p: float | None) -> str:
    return "–" if p is None else f"{p:.2g}"
