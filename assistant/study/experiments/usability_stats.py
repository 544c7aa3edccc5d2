"""The usability study's figures from its runs: Table IV, Tables V–VI, the headline, the seeds.

Everything here is computed from ``runs.Run`` values (never copied from the paper, whose
figures sit in ``PAPER`` only to be shown beside ours). Tests are paired two-tailed t-tests
(``phase1.paired_p``, ``scipy.stats.ttest_rel``), pairing a learner-off run with the learner-on
run of the same seed, user and object; reductions are fractions of the ``off`` condition
(0.38 = 38 % less). Rows: the three groups, ``nonbeginner`` (the paper's second group in study 2:
intermediate and advanced together) and ``all``.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

from assistant.study.assumptions import ASSUMPTION_NAMES, DEFAULT, Assumptions, one_conservative
from assistant.study.experiments.runs import Run, StudyResult
from assistant.study.experiments.usability import CONDITIONS

REDUCTIONS: tuple[str, ...] = (
    "time_reduction",
    "command_reduction",
    "time_reduction_orient",
    "command_reduction_orient",
)
"""The headline's reductions, as fractions of the ``off`` condition."""

PAPER: dict[str, Any] = {
    "time_reduction": 0.38,
    "commands": "about the same (p = 0.79 beginners, 0.47 non-beginners, 0.87 all)",
    "p_time": {"beginner": 0.021, "nonbeginner": 0.00042, "all": 0.00022},
    "p_commands": {"beginner": 0.79, "nonbeginner": 0.47, "all": 0.87},
    "first_trigger_median": 7,
    "satisfied": "21 of 32 runs (66 %)",
    "expected_with_orientation": "most objects within about ten commands",
}
"""Ralph & Moussa 2010, section IV-B and IV-C (Table IV's numbers are not in the text)."""

ROWS: tuple[str, ...] = ("beginner", "intermediate", "advanced", "nonbeginner", "all")
"""The rows of Tables IV–VI."""


def _mean(values: Sequence[float]) -> float | None:
    return round(float(statistics.fmean(values)), 4) if values else None


def _sd(values: Sequence[float]) -> float | None:
    return round(float(statistics.stdev(values)), 4) if len(values) > 1 else None


def _median(values: Sequence[float]) -> float | None:
    return float(statistics.median(values)) if values else None


def _reduction(base: float | None, other: float | None) -> float | None:
    """1 − other/base: 0.38 is 38 % less than ``base``."""
    if base is None or other is None or base == 0:
        return None
    return round(1.0 - other / base, 4)


def in_row(run: Run | Cell, split: str) -> bool:
    """Whether a run belongs to a row of Table IV (a group, ``nonbeginner`` or ``all``)."""
    if split == "all":
        return True
    if split == "nonbeginner":
        return run.group != "beginner"
    return run.group == split


def condition_figures(runs: Sequence[Run]) -> dict[str, Any]:
    """``runs``, ``grasped``, ``mean_commands``, ``mean_time_s``, ``first_trigger_median``."""
    triggers = [r.first_trigger for r in runs if r.first_trigger is not None]
    approaches = sum(r.approaches for r in runs)
    undone = sum(r.undone for r in runs)
    return {
        "runs": len(runs),
        "grasped": sum(r.grasped for r in runs),
        "mean_commands": _mean([r.commands for r in runs]),
        "mean_time_s": _mean([r.time_s for r in runs]),
        "first_trigger_median": _median(triggers),
        "sd_commands": _sd([r.commands for r in runs]),
        "sd_time_s": _sd([r.time_s for r in runs]),
        "mean_motion_s": _mean([r.motion_s for r in runs]),
        "triggered_runs": len(triggers),
        "approaches": approaches,
        "undone": undone,
        "satisfied_share": None if not approaches else round(1 - undone / approaches, 4),
        "within_ten_commands": sum(r.commands <= 10 for r in runs),
        "within_five_commands": sum(r.commands <= 5 for r in runs),
        "ceiling_commands": _mean([ceiling_commands(r) for r in runs]),
    }


def ceiling_commands(run: Run) -> int:
    """The run's commands had the learner's first move left only the close to say: the commands
    given until it moved, and the close no move makes (all of them if it never moved). A learner
    firing where this one did could save no more, so the mean bounds the command reduction."""
    if run.first_trigger is None:
        return run.commands
    return min(run.first_trigger + 1, run.commands)


@dataclass(frozen=True, slots=True)
class Cell:
    """The runs of one seed, user, object and condition, as one unit of a paired test."""

    seed: int | None
    user: str
    group: str
    object_name: str
    condition: str
    runs: int
    """How many sessions were averaged (1 in a simulated study; a person may have several)."""
    commands: float
    """Mean commands of those sessions."""
    time_s: float
    """Mean time of those sessions, seconds."""


def cells(runs: Sequence[Run], condition: str) -> dict[tuple[Any, str, str], Cell]:
    """The runs of ``condition`` by (seed, user, object), each key's sessions averaged.

    A person may grasp an object several times with the learner off and on (``--sessions``);
    every session counts, each key once, so the paired test pairs one mean with one mean.
    """
    grouped: dict[tuple[Any, str, str], list[Run]] = {}
    for r in runs:
        if r.condition == condition:
            grouped.setdefault((r.seed, r.user, r.object_name), []).append(r)
    return {
        key: Cell(
            *key[:2],
            group=rs[0].group,
            object_name=key[2],
            condition=condition,
            runs=len(rs),
            commands=statistics.fmean(r.commands for r in rs),
            time_s=statistics.fmean(r.time_s for r in rs),
        )
        for key, rs in grouped.items()
    }


def pairs(runs: Sequence[Run], a: str, b: str) -> list[tuple[Cell, Cell]]:
    """Conditions ``a`` and ``b`` paired by seed, user and object (both present), each side the
    mean of that key's sessions (``cells``), in the order the keys first appear in ``a``."""
    left, right = cells(runs, a), cells(runs, b)
    return [(cell, right[key]) for key, cell in left.items() if key in right]


def _p(pairs_: Sequence[tuple[Cell, Cell]], what: str) -> float | None:
    from assistant.study.experiments.phase1 import paired_p

    values = [(getattr(x, what), getattr(y, what)) for x, y in pairs_]
    return paired_p([v[0] for v in values], [v[1] for v in values])


def tests(runs: Sequence[Run], a: str = "off", b: str = "auto") -> dict[str, Any]:
    """Tables V–VI: per row, mean/SD/SE of times in both conditions and the paired t-tests."""
    rows = {}
    for split in ROWS:
        pp = [(x, y) for x, y in pairs(runs, a, b) if in_row(x, split)]
        if not pp:
            continue
        row: dict[str, Any] = {"pairs": len(pp)}
        for name, side in ((a, 0), (b, 1)):
            times = [p[side].time_s for p in pp]
            sd = _sd(times)
            row[name] = {
                "mean_time_s": _mean(times),
                "sd_time_s": sd,
                "se_time_s": None if sd is None else round(sd / math.sqrt(len(times)), 4),
                "mean_commands": _mean([p[side].commands for p in pp]),
            }
        row["p_time"] = _p(pp, "time_s")
        row["p_commands"] = _p(pp, "commands")
        rows[split] = row
    return rows


def table_iv(runs: Sequence[Run]) -> dict[str, dict[str, Any]]:
    """Table IV: mean commands and time per group and condition."""
    out: dict[str, dict[str, Any]] = {}
    for split in ROWS:
        row = {}
        for condition in CONDITIONS:
            chosen = [r for r in runs if r.condition == condition and in_row(r, split)]
            if chosen:
                row[condition] = {
                    "mean_commands": _mean([r.commands for r in chosen]),
                    "mean_time_s": _mean([r.time_s for r in chosen]),
                    "runs": len(chosen),
                }
        if row:
            out[split] = row
    return out


def per_seed(runs: Sequence[Run]) -> dict[str, Any]:
    """The headline reductions of each seed on its own, and their spread across seeds."""
    seeds = sorted({r.seed for r in runs if r.seed is not None})
    each = {}
    for seed in seeds:
        mine = [r for r in runs if r.seed == seed]
        each[str(seed)] = _headline(mine)
    spread = {}
    for key in REDUCTIONS:
        values = [v[key] for v in each.values() if v.get(key) is not None]
        spread[key] = {
            "mean": _mean(values),
            "sd": _sd(values),
            "min": min(values) if values else None,
            "max": max(values) if values else None,
        }
    return {"seeds": each, "spread": spread}


def _headline(runs: Sequence[Run]) -> dict[str, Any]:
    """The ``--json`` figures of a set of runs."""
    conditions = {
        c: condition_figures([r for r in runs if r.condition == c])
        for c in CONDITIONS
        if any(r.condition == c for r in runs)
    }

    def of(c: str, key: str) -> float | None:
        return conditions.get(c, {}).get(key)

    on = pairs(runs, "off", "auto")
    return {
        "conditions": conditions,
        "time_reduction": _reduction(of("off", "mean_time_s"), of("auto", "mean_time_s")),
        "command_reduction": _reduction(of("off", "mean_commands"), of("auto", "mean_commands")),
        "time_reduction_orient": _reduction(
            of("off", "mean_time_s"), of("auto_orient", "mean_time_s")
        ),
        "command_reduction_orient": _reduction(
            of("off", "mean_commands"), of("auto_orient", "mean_commands")
        ),
        "p_time": _p(on, "time_s"),
        "p_commands": _p(on, "commands"),
    }


def per_repetition(runs: Sequence[Run]) -> list[dict[str, Any]]:
    """Each repetition's ``--json`` conditions (the learning curve): the runs of the K-th time
    each user grasped each object."""
    out = []
    for repetition in sorted({r.repetition for r in runs}):
        mine = [r for r in runs if r.repetition == repetition]
        out.append({"repetition": repetition, "conditions": _json_conditions(mine)})
    return out


def user_cells(runs: Sequence[Run], condition: str) -> dict[tuple[Any, str], Cell]:
    """The runs of ``condition`` by (seed, user): the mean over the user's objects and
    repetitions, one unit per person, as a paired test across people needs them (a user's
    objects are not independent of each other)."""
    grouped: dict[tuple[Any, str], list[Run]] = {}
    for r in runs:
        if r.condition == condition:
            grouped.setdefault((r.seed, r.user), []).append(r)
    return {
        key: Cell(
            key[0],
            key[1],
            group=rs[0].group,
            object_name="*",
            condition=condition,
            runs=len(rs),
            commands=statistics.fmean(r.commands for r in rs),
            time_s=statistics.fmean(r.time_s for r in rs),
        )
        for key, rs in grouped.items()
    }


def per_user_p(runs: Sequence[Run], a: str = "off", b: str = "auto") -> dict[str, Any]:
    """Paired t-tests of ``a`` against ``b`` with one pair per user (``user_cells``)."""
    left, right = user_cells(runs, a), user_cells(runs, b)
    pp = [(cell, right[key]) for key, cell in left.items() if key in right]
    return {"users": len(pp), "p_time": _p(pp, "time_s"), "p_commands": _p(pp, "commands")}


def retimed(result: StudyResult, assumptions: Assumptions) -> list[Run]:
    """The study's runs with the time model's ``assumptions`` (its logs read again): the same
    sessions, so only an assumption of the time model can be changed so."""
    from assistant.study.experiments.runs import run_of

    return [run_of(s, assumptions=assumptions) for s in result.sessions]


def assumption_table(result: StudyResult) -> list[dict[str, Any]]:
    """Each unmeasured assumption at its registered and its conservative value: the headline
    with orientation, from the same logs where it is the time model's (None where it changes
    the sessions themselves: run ``--assume NAME``)."""
    base = _headline(result.runs)
    rows = []
    for name in ASSUMPTION_NAMES:
        if name == "jitter_deg":
            continue  # reported with jitter_m, together
        changed = one_conservative(name)
        row: dict[str, Any] = {
            "assumption": name,
            "registered": getattr(DEFAULT, name),
            "conservative": getattr(changed, name),
            "time_reduction_orient": base["time_reduction_orient"],
            "time_reduction_orient_conservative": None,
        }
        if changed.time_only and result.sessions:
            head = _headline(retimed(result, changed))
            row["time_reduction_orient_conservative"] = head["time_reduction_orient"]
        rows.append(row)
    return rows


def figures(result: StudyResult) -> dict[str, Any]:
    """Every figure: the ``--json`` keys first, then Table IV, Tables V–VI, seeds and the paper."""
    runs = result.runs
    head = _headline(runs)
    off = head["conditions"].get("off", {}).get("mean_commands")
    return {
        **head,
        "command_reduction_ceiling": {
            c: _reduction(off, v["ceiling_commands"])
            for c, v in head["conditions"].items()
            if c != "off"
        },
        "repetitions": per_repetition(runs),
        "per_user": {
            "auto": per_user_p(runs, "off", "auto"),
            "auto_orient": per_user_p(runs, "off", "auto_orient"),
        },
        "assumptions": assumption_table(result),
        "table_iv": table_iv(runs),
        "tests_auto": tests(runs, "off", "auto"),
        "tests_orient": tests(runs, "off", "auto_orient"),
        "per_seed": per_seed(runs),
        "seeds": result.seeds,
        "measured": sorted({r.measured for r in runs}),
        "wall_s": round(result.wall_s, 2),
        "paper": PAPER,
    }


JSON_CONDITION_KEYS: tuple[str, ...] = (
    "runs", "grasped", "mean_commands", "mean_time_s", "first_trigger_median",
)  # fmt: skip
"""The figures of each condition in ``--json``."""


def _json_conditions(runs: Sequence[Run]) -> dict[str, dict[str, Any]]:
    head = _headline(runs)["conditions"]
    return {c: {k: v[k] for k in JSON_CONDITION_KEYS} for c, v in head.items()}


def json_figures(result: StudyResult, conservative: StudyResult | None = None) -> dict[str, Any]:
    """Exactly the keys of ``--json`` (issues 18 and 30): the conditions, the reductions and
    p-values (over every repetition), each repetition's conditions, the per-user p-values (off
    against auto), and the ``conservative`` run's reductions with orientation (None without one)."""
    head = _headline(result.runs)
    users = per_user_p(result.runs, "off", "auto")
    extra = None
    if conservative is not None:
        low = _headline(conservative.runs)
        extra = {k: low[k] for k in ("time_reduction_orient", "command_reduction_orient")}
    return {
        "conditions": _json_conditions(result.runs),
        **{k: v for k, v in head.items() if k != "conditions"},
        "repetitions": per_repetition(result.runs),
        "conservative": extra,
        "per_user_p_time": users["p_time"],
        "per_user_p_commands": users["p_commands"],
    }


def rows(result: StudyResult) -> list[dict[str, Any]]:
    """One CSV row per run."""
    return [asdict(r) for r in result.runs]
