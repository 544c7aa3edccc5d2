"""The usability study (issues 18 and 30): every condition, the default seeds, 3 repetitions.

Target: the full study (15 users x objects 2..5 x 3 conditions x 3 seeds x 3 repetitions, the
comb practice before each user's objects) and its conservative run (off and auto_orient, every
unmeasured assumption least favourable) in at most 10 minutes on the project machine, with the
default learner settings. The sessions go to a temporary folder. ``--quick`` runs one seed. The
figures are the study's own (``--json`` keys of ``experiment study``) and its wall time.
"""

from __future__ import annotations

import time

from assistant.study.assumptions import CONSERVATIVE
from assistant.study.experiments import usability, usability_stats

SETTINGS = "personal"
"""The learner settings the study runs with (``experiment study``'s default)."""
REPETITIONS = 3


def run(quick: bool = False) -> dict[str, object]:
    seeds = usability.DEFAULT_SEEDS[:1] if quick else usability.DEFAULT_SEEDS
    started = time.perf_counter()
    plans = [usability.StudyPlan(), usability.StudyPlan(CONSERVATIVE, ("off", "auto_orient"))]
    result, conservative = usability.run_studies(
        seeds, plans, settings=SETTINGS, repetitions=REPETITIONS
    )
    wall = time.perf_counter() - started
    head = usability_stats.json_figures(result, conservative)
    figures: dict[str, object] = {
        "seeds": len(seeds),
        "runs": len(result.runs) + len(conservative.runs),
        "study_wall_s": round(wall, 1),
        "target_wall_s": None if quick else 600.0,
    }
    for condition, values in head["conditions"].items():
        for key in ("grasped", "mean_commands", "mean_time_s", "first_trigger_median"):
            figures[f"{condition}_{key}"] = values[key]
    for rep in head["repetitions"]:
        for condition, values in rep["conditions"].items():
            figures[f"r{rep['repetition']}_{condition}_mean_commands"] = values["mean_commands"]
    for key in (*usability_stats.REDUCTIONS, "p_time", "p_commands", "per_user_p_time",
                "per_user_p_commands"):  # fmt: skip
        figures[key] = head[key]
    for key, value in (head["conservative"] or {}).items():
        figures[f"conservative_{key}"] = value
    full = usability_stats.figures(result)
    for condition, ceiling in full["command_reduction_ceiling"].items():
        figures[f"command_reduction_ceiling_{condition}"] = ceiling
    orient = full["conditions"].get("auto_orient", {})
    figures["auto_orient_moves_kept"] = orient.get("satisfied_share")
    last = [r for r in result.runs if r.repetition == REPETITIONS and r.condition == "auto_orient"]
    figures["last_repetition_within_five"] = (
        sum(r.commands <= 5 for r in last) / len(last) if last else None
    )
    spread = usability_stats.per_seed(result.runs)["spread"]
    for key in usability_stats.REDUCTIONS:
        figures[f"{key}_seed_sd"] = spread[key]["sd"]
    return figures
