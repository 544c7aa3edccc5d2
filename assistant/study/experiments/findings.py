"""The paper's findings as tests on one seed's results, and the figures each seed contributes.

Each finding is a claim of the paper (III-A.4-5, III-B.4-5) turned into a rule that one seed's
results either meet or not. Directional claims ("offline better", "filtered better") hold when
the difference has the paper's sign and, where the paper gives a significance, the paired
two-tailed p is below 0.05 (the paper's own p are smaller; 0.05 is the usual bar). "No
difference" claims hold when p >= 0.05 (or no p: every difference equal). Level claims (an
accuracy the paper reports) hold when ours is at least the paper's figure minus
``LEVEL_SLACK`` (3 points): sampling alone moves a 20-session test by that much.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from assistant.study.experiments import phase2

ALPHA = 0.05
"""Significance bar of a directional finding on one seed."""
LEVEL_SLACK = 0.03
"""How far below the paper's accuracy ours may be and still count as reaching it."""


@dataclass(frozen=True, slots=True)
class Outcome:
    """One finding on one seed."""

    value: float | None
    """The figure the rule looks at (a difference, an accuracy); None when not measurable."""
    p: float | None
    agree: bool | None
    """Whether the paper's claim holds on this seed; None when it cannot be measured."""


@dataclass(frozen=True, slots=True)
class Finding:
    key: str
    paper: str
    """The claim as the paper states it."""
    measure: str
    """What we measure and when it counts as holding."""
    test: Callable[[Any], Outcome]


def _better(diff: float | None, p: float | None, sign: int = 1, need_p: bool = True) -> Outcome:
    if diff is None:
        return Outcome(None, p, None)
    right_way = diff * sign > 0
    significant = p is not None and p < ALPHA
    return Outcome(diff, p, right_way and (significant or not need_p))


def _same(diff: float | None, p: float | None) -> Outcome:
    if diff is None:
        return Outcome(None, p, None)
    return Outcome(diff, p, p is None or p >= ALPHA)


# -- Phase I ---------------------------------------------------------------------------------


def _pooled(results: dict[str, Any], scenario: str, group: str | None) -> tuple[float, Any]:
    for r in results["paper"].pooled:
        if r["scenario"] == scenario and r["group"] == group:
            return r["offline_net"] - r["online_net"], r["p_value"]
    raise KeyError((scenario, group))


def _precision(results: dict[str, Any], predictor: str) -> float | None:
    for r in results["baseline"]["rows"]:
        if r["predictor"] == predictor and r["threshold"] is None:
            return r["precision"]
    return None


def _phase1_findings() -> list[Finding]:
    found = [
        Finding(
            "s1_per_user",
            "scenario 1 (per user): most points favour the offline table (Figs. 4-6)",
            "offline − online net, pooled over users, objects 3-5 and thresholds, > 0",
            lambda r: _better(*_pooled(r, "per_user", None), need_p=False),
        )
    ]
    for group, p_text in (
        ("beginner", "0.00002"),
        ("intermediate", "0.002"),
        ("advanced", "0.002"),
    ):
        found.append(
            Finding(
                f"s2_within_group_{group}",
                f"scenario 2 (within a group), {group}: offline better, p < {p_text}",
                "offline − online > 0 with paired p < 0.05",
                lambda r, g=group: _better(*_pooled(r, "within_group", g)),
            )
        )
    found += [
        Finding(
            "s3_all_users",
            "scenario 3 (all users): offline better, p < 0.00001",
            "offline − online > 0 with paired p < 0.05",
            lambda r: _better(*_pooled(r, "all_users", None)),
        ),
        Finding(
            "s4_beginner",
            "scenario 4 (per-user sequence), beginner: *online* better, p < 0.02",
            "offline − online < 0 with paired p < 0.05",
            lambda r: _better(*_pooled(r, "per_user_sequence", "beginner"), sign=-1),
        ),
    ]
    for group, p_text in (("intermediate", "0.1"), ("advanced", "0.2")):
        found.append(
            Finding(
                f"s4_{group}",
                f"scenario 4, {group}: no difference (p > {p_text})",
                "paired p >= 0.05 (or no variation)",
                lambda r, g=group: _same(*_pooled(r, "per_user_sequence", g)),
            )
        )
    found.append(
        Finding(
            "baseline",
            "the prediction algorithm predicts better than command frequencies (Other findings)",
            "top-1 precision (a guess before every command), paper's − frequency's, > 0",
            lambda r: _better(
                _diff(_precision(r, "paper"), _precision(r, "frequency")), None, need_p=False
            ),
        )
    )
    return found


PHASE1_FINDINGS: tuple[Finding, ...] = tuple(_phase1_findings())


def phase1_figures(results: dict[str, Any]) -> dict[str, float | None]:
    """Every number of one seed's phase 1, flat: name -> value."""
    out: dict[str, float | None] = {"patterns": results["corpus"]["patterns"]}
    for name in ("paper", "backoff"):
        prefix = "" if name == "paper" else "backoff "
        for r in results[name].pooled:
            key = f"{prefix}{r['scenario']}/{r['group'] or 'all'}"
            out[f"{key}: offline − online"] = r["offline_net"] - r["online_net"]
            out[f"{key}: p"] = r["p_value"]
        for r in results[name].rows:
            key = f"{prefix}{r['scenario']}/{r['group'] or 'all'}/t={r['threshold']:.1f}"
            out[f"{key}: offline − online"] = r["offline_net"] - r["online_net"]
    for r in results["baseline"]["rows"]:
        t = "none" if r["threshold"] is None else f"{r['threshold']:.1f}"
        out[f"baseline {r['predictor']} t={t}: precision"] = r["precision"]
        out[f"baseline {r['predictor']} t={t}: net"] = r["net"]
    return out


# -- Phase II --------------------------------------------------------------------------------


def _diff(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None else a - b


def _means(result: phase2.Phase2Result) -> dict[tuple[str, int, int], float | None]:
    return {
        (r["variant"], r["train_window"], r["test_window"]): r["mean"]
        for r in phase2.rows(result, ("unfiltered", "filtered"))
    }


def _cells(result, variant: str, cells: Sequence[tuple[int, int]]) -> float | None:
    means = _means(result)
    values = [means.get((variant, w, tw)) for w, tw in cells]
    values = [v for v in values if v is not None]
    return float(np.mean(values)) if values else None


def _pairs(train: Sequence[int], test: Sequence[int]) -> list[tuple[int, int]]:
    return [(w, t) for w in train for t in test]


def _level(value: float | None, paper: float) -> Outcome:
    if value is None:
        return Outcome(None, None, None)
    return Outcome(value, None, value >= paper - LEVEL_SLACK)


def _paired(result, w: int, tw: int) -> tuple[float | None, float | None]:
    from assistant.study.experiments.phase1 import paired_p

    pairs = [
        (a, b)
        for a, b in zip(
            result.accuracy[("unfiltered", w, tw)],
            result.accuracy[("filtered", w, tw)],
            strict=True,
        )
        if not (math.isnan(a) or math.isnan(b))
    ]
    if not pairs:
        return None, None
    diff = float(np.mean([b - a for a, b in pairs]))
    return diff, paired_p([b for _, b in pairs], [a for a, _ in pairs])


def _filtered_better_at_2(result) -> Outcome:
    outcomes = [_better(*_paired(result, w, 2)) for w in (2, 3, 4)]
    if any(o.agree is None for o in outcomes):
        return Outcome(None, None, None)
    diffs = [o.value for o in outcomes if o.value is not None]
    worst_p = max((o.p for o in outcomes if o.p is not None), default=None)
    return Outcome(float(np.mean(diffs)), worst_p, all(o.agree for o in outcomes))


def _aggregate(result) -> Outcome:
    a = phase2.aggregate_test(result, "filtered")
    diff = _diff(a["mean"], a["unfiltered_mean"])
    if diff is None:
        return Outcome(None, a["p_value"], None)
    p = a["p_value"]
    return Outcome(diff, p, diff > 0 and p is not None and p < 0.10)


PHASE2_FINDINGS: tuple[Finding, ...] = (
    Finding(
        "unfiltered_test_2_3",
        "unfiltered, test window 2-3 (train 2-4): 81.3-92.5 %",
        "mean of those six cells >= 81.3 % − 3 points",
        lambda r: _level(
            _cells(r, "unfiltered", [(w, t) for w in (2, 3, 4) for t in (2, 3)]), 0.813
        ),
    ),
    Finding(
        "unfiltered_test_4_5",
        "unfiltered, train 3-4, test 4-5: 96.1-97.5 % (the best)",
        "mean of those four cells >= 96.1 % − 3 points",
        lambda r: _level(_cells(r, "unfiltered", _pairs((3, 4), (4, 5))), 0.961),
    ),
    Finding(
        "rises_with_test_window",
        "accuracy rises with the test window (Figs. 14-17)",
        "unfiltered, train 3: test 5 − test 2 > 0",
        lambda r: _better(
            _diff(_cells(r, "unfiltered", [(3, 5)]), _cells(r, "unfiltered", [(3, 2)])),
            None,
            need_p=False,
        ),
    ),
    Finding(
        "filtered_better_test_2",
        "test window 2: filtered better by 5-14 points, p < 0.01 (train 2-4)",
        "filtered − unfiltered > 0 with paired p < 0.05 at each of train 2, 3, 4",
        _filtered_better_at_2,
    ),
    Finding(
        "filtered_train3_test2",
        "train 3, test 2, filtered: 97 %",
        ">= 97 % − 3 points",
        lambda r: _level(_cells(r, "filtered", [(3, 2)]), 0.97),
    ),
    Finding(
        "filtered_train3_test3",
        "train 3, test 3, filtered: 95 %",
        ">= 95 % − 3 points",
        lambda r: _level(_cells(r, "filtered", [(3, 3)]), 0.95),
    ),
    Finding(
        "filtered_train4_test5",
        "train 4, test 5: 100 % (the best pair)",
        "filtered >= 100 % − 3 points",
        lambda r: _level(_cells(r, "filtered", [(4, 5)]), 1.0),
    ),
    Finding(
        "aggregate",
        "all pairs together: filtered better at 90 % confidence, equal at 95 % (Table III)",
        "filtered − unfiltered > 0 with paired p < 0.10 over every pair and batch",
        _aggregate,
    ),
)


def phase2_figures(result: phase2.Phase2Result) -> dict[str, float | None]:
    """Every number of one seed's phase 2 (one reading), flat: name -> value."""
    out: dict[str, float | None] = {}
    for r in phase2.rows(result):
        key = f"{result.label} {r['variant']} train {r['train_window']} test {r['test_window']}"
        out[f"{key}: accuracy"] = r["mean"]
        if r["coverage"] is not None:
            out[f"{key}: coverage"] = r["coverage"]
    a = phase2.aggregate_test(result, "filtered")
    out[f"{result.label} aggregate: filtered − unfiltered"] = _diff(a["mean"], a["unfiltered_mean"])
    out[f"{result.label} aggregate: p"] = a["p_value"]
    return out


def judge(findings: Sequence[Finding], per_seed: Sequence[Any]) -> list[dict[str, Any]]:
    """Each finding over the seeds: the values, how many seeds agree, the verdict."""
    from assistant.study.experiments.seeds import interval, verdict

    rows = []
    for f in findings:
        outcomes = [f.test(r) for r in per_seed]
        measured = [o for o in outcomes if o.agree is not None]
        agree = sum(bool(o.agree) for o in measured)
        rows.append(
            {
                "finding": f.key,
                "paper": f.paper,
                "measure": f.measure,
                **{k: v for k, v in interval(o.value for o in outcomes).items() if k != "n"},
                "seeds": len(outcomes),
                "measured": len(measured),
                "agree": agree,
                "verdict": verdict(agree, len(measured)),
                "values": [o.value for o in outcomes],
                "p_values": [o.p for o in outcomes],
            }
        )
    return rows
