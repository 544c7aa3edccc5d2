"""The paper's Phase I experiments: offline minus online net correct predictions, four scenarios.

What is run (paper III-A.3-5; our reading where the text is silent):

- A predictor starts every ordering ("chain") of sessions with an empty table and learns every
  command as it comes (predict, score, then learn). *Offline*: the table is kept from one session
  of the chain to the next. *Online*: the table is cleared before every session, so it only ever
  knows the current session — the same for every scenario.
- The chains: 1 ``per_user`` — each user alone, objects 2..5; 2 ``within_group`` — per group, all
  its users on object 2 (in study order), then all on object 3, ...; 3 ``all_users`` — the same
  over all users; 4 ``per_user_sequence`` — per group, each user does objects 2..5 before the
  next user starts.
- A *point* is one (user, object) session pair: its offline and its online net (+1 per right,
  −1 per wrong prediction) at one threshold. Scenarios 1-3 leave object 2 out, as the paper's
  figures do; scenario 4 keeps every object but the first session of each chain (which has no
  previous knowledge, so offline = online there by construction).
- Paired two-tailed t-tests (``scipy.stats.ttest_rel``) pair each point's offline net with its
  online net, per scenario (and per group for scenarios 2 and 4), per threshold, and pooled over
  all thresholds. A test over points whose differences are all zero has no p (None).
- Because the pattern C, its clearing and the table do not depend on the threshold, each chain
  is run once and scored at every threshold from the same trace.
- Baseline ("Other findings"): on the ``all_users`` chain, offline, the paper's predictor
  against the most-frequent-command predictor at each threshold, and both without a threshold
  (top-1 over all commands); plus which commands the paper's predictor predicts, against how
  often they occur.
- The back-off predictor is run through the same scenarios beside the paper's, never instead.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

from assistant.learning import THRESHOLDS, PatternTable, make_predictor
from assistant.study.experiments.study import Study

_LOGGER = logging.getLogger(__name__)

SCENARIOS: tuple[str, ...] = ("per_user", "within_group", "all_users", "per_user_sequence")
SCENARIO_TITLES: dict[str, str] = {
    "per_user": "1: per user, object to object",
    "within_group": "2: within a group, object to object",
    "all_users": "3: all users, object to object",
    "per_user_sequence": "4: per-user sequence within a group",
}
GROUPED: frozenset[str] = frozenset({"within_group", "per_user_sequence"})

Trace = list[tuple[str | None, float, str]]
"""Per command: the predictor's best guess (None if it had none), its probability, the actual."""


@dataclass(frozen=True, slots=True)
class Point:
    scenario: str
    group: str
    user: str
    object_name: str
    threshold: float
    offline_net: int
    online_net: int


@dataclass(slots=True)
class Phase1Result:
    """Everything phase 1 measured."""

    predictor: str
    points: list[Point] = field(default_factory=list)
    rows: list[dict[str, Any]] = field(default_factory=list)
    pooled: list[dict[str, Any]] = field(default_factory=list)


def chains(study: Study, scenario: str) -> list[tuple[str | None, list[tuple[str, str]]]]:
    """The scenario's orderings of (user, object): (group or None, order) each."""
    objects = study.objects
    if scenario == "per_user":
        return [(study.groups[u], [(u, o) for o in objects]) for u in study.users]
    if scenario == "within_group":
        return [
            (g, [(u, o) for o in objects for u in study.users_of(g)]) for g in study.group_names
        ]
    if scenario == "all_users":
        return [(None, [(u, o) for o in objects for u in study.users])]
    if scenario == "per_user_sequence":
        return [
            (g, [(u, o) for u in study.users_of(g) for o in objects]) for g in study.group_names
        ]
    raise ValueError(f"expected a scenario in {SCENARIOS}, actually: {scenario!r}")


def trace(predictor: Any, commands: Sequence[str]) -> Trace:
    """Reset the context, then for each command: best guess (threshold-free), observe."""
    out: Trace = []
    predictor.reset()
    for command in commands:
        guess = predictor.predict()
        if guess is None:
            out.append((None, 0.0, command))
        else:
            out.append((guess.command, guess.probability, command))
        predictor.observe(command)
    return out


def score(traces: Sequence[Trace], threshold: float | None) -> tuple[int, int, int]:
    """(predictions, correct, net) of guesses with p >= threshold (every guess if None)."""
    predictions = correct = 0
    for t in traces:
        for guess, p, actual in t:
            if guess is not None and (threshold is None or p >= threshold):
                predictions += 1
                correct += guess == actual
    return predictions, correct, 2 * correct - predictions


def paired_p(a: Sequence[float], b: Sequence[float]) -> float | None:
    """Two-tailed paired t-test p-value; None when it is undefined (n < 2 or no variation)."""
    from scipy import stats

    if len(a) < 2:
        return None
    diffs = [x - y for x, y in zip(a, b, strict=True)]
    if all(d == diffs[0] for d in diffs):
        return None  # no variation in the differences: t is undefined
    p = float(stats.ttest_rel(a, b).pvalue)
    return None if math.isnan(p) else p


def _online_traces(study: Study, name: str) -> dict[tuple[str, str], list[Trace]]:
    predictor = make_predictor(name, threshold=None)
    out: dict[tuple[str, str], list[Trace]] = {}
    for key, sessions in study.sessions.items():
        for s in sessions:
            predictor.forget()
            out.setdefault(key, []).append(trace(predictor, s.commands))
    return out


def _offline_traces(study: Study, name: str, order: list[tuple[str, str]]):
    predictor = make_predictor(name, threshold=None)
    return {key: [trace(predictor, s.commands) for s in study.of(*key)] for key in order}


def run_phase1(
    study: Study, *, predictor: str = "paper", thresholds: Sequence[float] = THRESHOLDS
) -> Phase1Result:
    """All four scenarios for one predictor (``paper`` or ``backoff``)."""
    result = Phase1Result(predictor=predictor)
    online = _online_traces(study, predictor)
    for scenario in SCENARIOS:
        for group, order in chains(study, scenario):
            offline = _offline_traces(study, predictor, order)
            for i, key in enumerate(order):
                if not study.of(*key):
                    continue
                user, obj = key
                if scenario == "per_user_sequence":
                    if i == 0:
                        continue
                elif obj == study.objects[0]:
                    continue
                for t in thresholds:
                    result.points.append(
                        Point(
                            scenario,
                            group or study.groups[user],
                            user,
                            obj,
                            t,
                            score(offline[key], t)[2],
                            score(online[key], t)[2],
                        )
                    )
    _aggregate(result, study, thresholds)
    return result


def _aggregate(result: Phase1Result, study: Study, thresholds: Sequence[float]) -> None:
    for scenario in SCENARIOS:
        groups: list[str | None] = [None]
        if scenario in GROUPED:
            groups += study.group_names
        for group in groups:
            mine = [
                p
                for p in result.points
                if p.scenario == scenario and (group is None or p.group == group)
            ]
            for t in thresholds:
                at = [p for p in mine if p.threshold == t]
                result.rows.append(
                    {
                        "scenario": scenario,
                        "group": group,
                        "threshold": t,
                        "offline_net": sum(p.offline_net for p in at),
                        "online_net": sum(p.online_net for p in at),
                        "points": len(at),
                        "p_value": paired_p(
                            [p.offline_net for p in at], [p.online_net for p in at]
                        ),
                    }
                )
            result.pooled.append(
                {
                    "scenario": scenario,
                    "group": group,
                    "offline_net": sum(p.offline_net for p in mine),
                    "online_net": sum(p.online_net for p in mine),
                    "points": len(mine),
                    "p_value": paired_p(
                        [p.offline_net for p in mine], [p.online_net for p in mine]
                    ),
                }
            )


def run_baseline(study: Study, *, thresholds: Sequence[float] = THRESHOLDS) -> dict[str, Any]:
    """The paper's algorithm vs the frequency baseline (and back-off) on the all-users chain."""
    order = chains(study, "all_users")[0][1]
    traces = {
        name: [t for ts in _offline_traces(study, name, order).values() for t in ts]
        for name in ("paper", "frequency", "backoff")
    }
    n_commands = sum(len(t) for t in traces["paper"])
    rows = []
    for name in ("paper", "frequency", "backoff"):
        for t in [*thresholds, None]:
            predictions, correct, net = score(traces[name], t)
            rows.append(
                {
                    "predictor": name,
                    "threshold": t,
                    "commands": n_commands,
                    "predictions": predictions,
                    "correct": correct,
                    "net": net,
                    "precision": correct / predictions if predictions else None,
                }
            )
    predicted: dict[str, int] = {}
    for tr in traces["paper"]:
        for guess, p, _ in tr:
            if guess is not None and p >= 0.7:
                predicted[guess] = predicted.get(guess, 0) + 1
    occurring: dict[str, int] = {}
    for s in study.all_sessions():
        for c in s.commands:
            occurring[c] = occurring.get(c, 0) + 1
    n_pred = max(sum(predicted.values()), 1)
    shares = [
        {
            "command": c,
            "share_of_predictions": predicted.get(c, 0) / n_pred,
            "share_of_commands": n / n_commands,
        }
        for c, n in sorted(occurring.items(), key=lambda kv: -kv[1])
    ]
    return {"rows": rows, "shares_at_0.7": shares}


def corpus_patterns(study: Study) -> dict[str, Any]:
    """The pattern table of the whole folder: how many patterns recur, by length."""
    table = PatternTable().fit([s.commands for s in study.all_sessions()])
    return {
        "sessions": len(study),
        "commands": table.n_commands_,
        "patterns": table.n_patterns_,
        "by_length": table.length_histogram(),
    }


def run_all(study: Study, *, thresholds: Sequence[float] = THRESHOLDS) -> dict[str, Any]:
    """Everything phase 1 reports, as plain data."""
    paper = run_phase1(study, predictor="paper", thresholds=thresholds)
    backoff = run_phase1(study, predictor="backoff", thresholds=thresholds)
    return {
        "corpus": corpus_patterns(study),
        "paper": paper,
        "backoff": backoff,
        "baseline": run_baseline(study, thresholds=thresholds),
    }


def figures(results: dict[str, Any]) -> dict[str, Any]:
    """The ``--json`` form: the scenario rows, the baseline comparison, back-off beside."""
    keep = ("scenario", "group", "threshold", "offline_net", "online_net", "points", "p_value")
    return {
        "scenarios": [{k: r[k] for k in keep} for r in results["paper"].rows],
        "pooled": results["paper"].pooled,
        "baseline": results["baseline"]["rows"],
        "backoff": [{k: r[k] for k in keep} for r in results["backoff"].rows],
        "patterns": results["corpus"]["patterns"],
    }


def points_table(result: Phase1Result) -> list[dict[str, Any]]:
    return [asdict(p) for p in result.points]
