"""Score Moonshine alone (A), Whisper alone (B), Whisper + Moonshine (C, and the upgrade-only
variant) and CPU (D) from clips.json, whisper.json, moonshine_files.json, moonshine_utts.json.
Main venv (read-only use of the project's parser and normalizer):

    bash run_all.sh runs: .venv/bin/python score.py > results.md
"""

from __future__ import annotations

import json
import math
import os
import statistics
from collections import Counter
from pathlib import Path

from prepare import plain

from assistant.language.parser import CommandParser
from assistant.speech.hear import ASK_CONFIDENCE, EXECUTE_CONFIDENCE, meaning
from assistant.speech.whisper import spoken, unrepeated

HERE = Path(__file__).resolve().parent
PARSER = CommandParser()
SETS = {
    "s1": "1 speech-real (20)",
    "s2": "2 fixtures real (46)",
    "s3": "3 one person one..five (200)",
    "s4": "4 commands of 1+2 in real noise 10 dB (84)",
}
CMD_COLS = [
    "right_at_once",
    "asked_right",
    "asked_wrong",
    "wrong_motion",
    "wrong_other",
    "halted",
    "refused",
    "other",
]
NON_COLS = ["executed_motion", "executed_other", "halted", "asked", "refused"]


def norm(text: str) -> str:
    return unrepeated(spoken(text or ""))


def m_parse(text: str) -> tuple[list | None, bool]:
    r = PARSER.parse(norm(text))
    return plain(meaning(r)), bool(r.is_stop)


def is_motion(key) -> bool:
    return key is not None and key[0] == "command"


# ---- per-utterance actions: ("exec"|"ask"|"refuse"|"halt", key) --------------------------------
def whisper_action(u: dict) -> tuple[str, list | None]:
    if u["meaning"] is None:
        return ("refuse", None)
    if u["stop"] and not u["ask"]:
        return ("exec", u["meaning"])
    return ("ask" if u["ask"] else "exec", u["meaning"])


def combined_action(u: dict, m: list | None, m_stop: bool, only_upgrade: bool = False):
    act, x = whisper_action(u)
    if only_upgrade:
        return ("exec", x) if act == "ask" and m == x else (act, x)
    if act == "exec" and u["stop"]:
        return (act, x)  # 1. Whisper's stop stands
    if m_stop:
        return ("halt", m)  # 2. Moonshine hears stop: halt
    if act == "exec":
        return ("exec", x) if m == x else ("ask", x)  # 3.
    if act == "ask":
        return ("exec", x) if m == x else ("ask", x)  # 4.
    return ("ask", m) if m is not None else ("refuse", None)  # 5.


def moonshine_action(text: str, logprobs: list[float], confident: bool):
    m, stop = m_parse(text)
    if m is None:
        return ("refuse", None)
    if stop or not confident:
        return ("exec", m)
    p = math.exp(sum(logprobs))
    return (
        ("exec", m)
        if p >= EXECUTE_CONFIDENCE
        else ("ask", m)
        if p >= ASK_CONFIDENCE
        else ("refuse", None)
    )


# ---- per-clip outcome -------------------------------------------------------------------------
def outcome(clip: dict, actions: list[tuple[str, list | None]]) -> str:
    want = clip["want"]
    execs = [k for a, k in actions if a in ("exec", "halt")]
    asks = [k for a, k in actions if a == "ask"]
    stop_taken = any(k is not None and k[2] == "stop" for k in execs)
    if not want:
        if any(is_motion(k) for k in execs):
            return "executed_motion"
        if any(k[2] != "stop" for k in execs):
            return "executed_other"
        return "halted" if stop_taken else "asked" if asks else "refused"
    if any(is_motion(k) and k not in want for k in execs):
        return "wrong_motion"
    if execs == want and not asks:
        return "right_at_once"
    if stop_taken and want[0][2] != "stop" and all(k[2] == "stop" for k in execs):
        return "halted"
    if execs and execs != want:
        return "wrong_other"
    if not execs and want[0] in asks:
        return "asked_right"
    if not execs and asks:
        return "asked_wrong"
    if not execs:
        return "refused"
    return "other"


def _head(columns: list[str]) -> list[str]:
    """A Markdown table's heading and rule, deciders down the side."""
    return ["| decider | " + " | ".join(columns) + " |", "|---" * (len(columns) + 1) + "|"]


def table(rows: dict[str, dict[str, Counter]], clips: list[dict], title: str) -> list[str]:
    out = [f"\n### {title}"]
    for s, label in SETS.items():
        cs = [c for c in clips if c["set"] == s]
        cmd = [c for c in cs if c["want"]]
        non = [c for c in cs if not c["want"]]
        stops = [c for c in cmd if c["want"][0][2] == "stop"]
        if cmd:
            out.append(f"\nSet {label}: command clips n={len(cmd)} (stop clips n={len(stops)})\n")
            out += _head([*CMD_COLS, "stop recall"])
            for name, per in rows.items():
                cnt = Counter(per[c["id"]] for c in cmd)
                rec = sum(per[c["id"]] == "right_at_once" for c in stops)
                out.append(
                    f"| {name} | "
                    + " | ".join(str(cnt[k]) for k in CMD_COLS)
                    + f" | {rec}/{len(stops)} |"
                )
        if non:
            out.append(f"\nSet {label}: not-a-command clips n={len(non)}\n")
            out += _head(NON_COLS)
            for name, per in rows.items():
                cnt = Counter(per[c["id"]] for c in non)
                out.append(f"| {name} | " + " | ".join(str(cnt[k]) for k in NON_COLS) + " |")
    return out


def pct(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[int(q * (len(xs) - 1))]


def main() -> None:
    clips = json.loads((HERE / "clips.json").read_text())
    wh = json.loads((HERE / "whisper.json").read_text())
    sfx = os.environ.get("MOONSHINE_SUFFIX", "")
    mf = json.loads((HERE / f"moonshine_files{sfx}.json").read_text())
    mu = json.loads((HERE / f"moonshine_utts{sfx}.json").read_text())
    clips = [c for c in clips if c["id"] in wh and c["id"] in mf]  # (a partial smoke run)
    rows: dict[str, dict[str, str]] = {
        k: {}
        for k in (
            "A Moonshine alone",
            "A' Moonshine + own confidence",
            "B Whisper alone",
            "C Whisper + Moonshine",
            "C' upgrade asks only",
        )
    }
    changed = []
    for c in clips:
        i = c["id"]
        m = mf[i]
        rows["A Moonshine alone"][i] = outcome(
            c, [moonshine_action(m["text"], m["logprobs"], False)]
        )
        rows["A' Moonshine + own confidence"][i] = outcome(
            c, [moonshine_action(m["text"], m["logprobs"], True)]
        )
        utts = wh[i]["utts"]
        rows["B Whisper alone"][i] = outcome(c, [whisper_action(u) for u in utts])
        acts, acts_up = [], []
        for u in utts:
            mm, ms = m_parse(mu[u["npy"]]["text"])
            acts.append(combined_action(u, mm, ms))
            acts_up.append(combined_action(u, mm, ms, only_upgrade=True))
        rows["C Whisper + Moonshine"][i] = outcome(c, acts)
        rows["C' upgrade asks only"][i] = outcome(c, acts_up)
        if rows["C Whisper + Moonshine"][i] != rows["B Whisper alone"][i]:
            changed.append(
                (
                    i,
                    c["said"],
                    rows["B Whisper alone"][i],
                    rows["C Whisper + Moonshine"][i],
                    [u["text"] for u in utts],
                    [mu[u["npy"]]["text"] for u in utts],
                )
            )
    out = ["# Results (generated by score.py)"]
    out += table(
        {k: rows[k] for k in ("A Moonshine alone", "A' Moonshine + own confidence")},
        clips,
        "A. Moonshine alone (whole clip)",
    )
    out += table(
        {k: rows[k] for k in ("B Whisper alone", "C Whisper + Moonshine", "C' upgrade asks only")},
        clips,
        "B/C. Whisper alone vs with Moonshine's second opinion",
    )
    # all people's command clips at once (sets 1, 2's pocketsphinx part has none, 4); s2 repeats s1
    out.append(
        "\n### Totals over distinct people's command clips (set 1 + set 4; set 2's command clips are set 1's files)\n"  # noqa: E501
    )
    cmd = [c for c in clips if c["want"] and c["set"] in ("s1", "s4")]
    out.append(f"n={len(cmd)}\n\n| decider | " + " | ".join(CMD_COLS) + " |")
    out.append("|---" * (len(CMD_COLS) + 1) + "|")
    for name, per in rows.items():
        cnt = Counter(per[c["id"]] for c in cmd)
        out.append(f"| {name} | " + " | ".join(str(cnt[k]) for k in CMD_COLS) + " |")
    # set 3: raw word accuracy
    out.append("\n### Set 3: raw transcript word accuracy (normalized), n=200\n")
    s3 = [c for c in clips if c["set"] == "s3"]
    wexact = wcont = mexact = mcont = 0
    per_word = Counter()
    for c in s3:
        w = c["said"]
        mt = norm(mf[c["id"]]["text"])
        wt = " ".join(norm(u["free"] or "") for u in wh[c["id"]]["utts"]).strip()
        mexact += mt == w
        mcont += w in mt.split()
        wexact += wt == w
        wcont += w in wt.split()
        per_word[(w, "M")] += mt == w
        per_word[(w, "W")] += wt == w
    out.append(
        f"| recognizer | exact | contains the word |\n|---|---|---|\n"
        f"| Moonshine base-en | {mexact}/200 | {mcont}/200 |\n| Whisper tiny.en free decode | {wexact}/200 | {wcont}/200 |"  # noqa: E501
    )
    out.append(
        "\nper word exact (M / W): "
        + ", ".join(
            f"{w} {per_word[(w, 'M')]}/{per_word[(w, 'W')]}"
            for w in ("one", "two", "three", "four", "five")
        )
    )
    # D: CPU
    out.append("\n### D. CPU ms per clip (time.process_time, one thread each, same run)\n")
    out.append(
        "| clips | n | audio s median | Moonshine whole clip med / p95 | Moonshine on Whisper's utterances med / p95 | Whisper final decode med / p95 | Whisper all decodes (drafts too) med / p95 |"  # noqa: E501
    )
    out.append("|---|---|---|---|---|---|---|")
    for s in [*SETS, "all"]:
        cs = [c for c in clips if s == "all" or c["set"] == s]
        cs_u = [c for c in cs if wh[c["id"]]["utts"]]
        mfile = [mf[c["id"]]["cpu_ms"] for c in cs]
        mutt = [sum(mu[u["npy"]]["cpu_ms"] for u in wh[c["id"]]["utts"]) for c in cs_u]
        wfin = [sum(u["decode_ms"] or 0 for u in wh[c["id"]]["utts"]) for c in cs_u]
        wall = [wh[c["id"]]["decode_ms_all"] for c in cs_u]
        aud = [mf[c["id"]]["audio_s"] for c in cs]
        if not cs_u:
            continue
        f = lambda xs: f"{statistics.median(xs):.0f} / {pct(xs, 0.95):.0f}"  # noqa: E731
        out.append(
            f"| {s} | {len(cs)} ({len(cs_u)} with an utterance) | {statistics.median(aud):.2f} | {f(mfile)} | {f(mutt)} | {f(wfin)} | {f(wall)} |"  # noqa: E501
        )
    out.append(f"\n### Clips whose outcome C changes from B ({len(changed)})\n")
    for i, said, b, cc, wt, mt in changed:
        out.append(f"- {i} said={said!r}: {b} -> {cc}; whisper={wt} moonshine={mt}")
    print("\n".join(out))
    (HERE / f"outcomes{sfx}.json").write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
