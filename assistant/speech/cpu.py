"""One code path for Whisper's arithmetic on every x86-64 CPU, so a recording gets one decision.

CTranslate2 picks its kernels when a model first runs: its own by the instruction set
(``CT2_FORCE_CPU_ISA``: AVX-512 where the CPU has it, else AVX2), and the matrix products from
Intel MKL on Intel CPUs but oneDNN on others (``CT2_USE_MKL``), which dispatches by instruction
set in turn (``ONEDNN_MAX_CPU_ISA``). Each choice moves Whisper's scores in their last digits,
and a clip near a threshold of ``hear.decide`` then gets another decision on another machine.
``pin_ctranslate2`` fixes all three before the library is imported (it reads ``CT2_USE_MKL``
then, the other two when a model loads): AVX2 and oneDNN, which every x86-64 CPU since 2013
runs. What that costs and how far decisions moved without it is measured by
``benchmarks speech`` (``docs/speech.md``).

A variable already set in the environment is left as it is (set to the empty string, it leaves
the choice to the library): ``CT2_FORCE_CPU_ISA=AVX2`` gives the pinned path, and the benchmark
runs the library's own choice beside it.
"""

from __future__ import annotations

import logging
import os
import platform
from collections.abc import MutableMapping
from pathlib import Path

PINNED: dict[str, str] = {
    "CT2_FORCE_CPU_ISA": "AVX2",
    "CT2_USE_MKL": "0",
    "ONEDNN_MAX_CPU_ISA": "AVX2",
}
"""The code path every x86-64 machine with AVX2 runs Whisper on."""
CPUINFO = Path("/proc/cpuinfo")


def cpu_flags(cpuinfo: Path = CPUINFO) -> frozenset[str]:
    """The CPU's feature flags (``avx2``, ``avx512f``...), empty where the kernel does not say."""
    try:
        text = cpuinfo.read_text()
    except OSError:
        return frozenset()
    for line in text.splitlines():
        if line.startswith("flags"):
            return frozenset(line.partition(":")[2].split())
    return frozenset()


def best_isa(flags: frozenset[str]) -> str:
    """The instruction set CTranslate2 would choose on a CPU with ``flags``.

    >>> best_isa(frozenset({"avx", "avx2", "fma"}))
    'AVX2'
    """
    if {"avx512f", "avx512bw", "avx512vl", "avx512dq"} <= flags:
        return "AVX512"
    if "avx2" in flags:
        return "AVX2"
    return "AVX" if "avx" in flags else "GENERIC"


def pin_ctranslate2(environ: MutableMapping[str, str] = os.environ) -> dict[str, str]:
    """Fix CTranslate2's code path (module docstring), before ``import ctranslate2``; returns
    the settings in force (those the environment had, and those set here).

    On a CPU without AVX2, or not x86-64, nothing is pinned: the library's choice is the only
    one it can run.
    """
    if platform.machine().lower() not in ("x86_64", "amd64") or "avx2" not in cpu_flags():
        return {}
    for name, value in PINNED.items():
        environ.setdefault(name, value)
    return {name: environ[name] for name in PINNED}


def isa_report() -> str:
    """One line for logs and CI: the CPU's best instruction set and the path Whisper runs on."""
    path = pin_ctranslate2(dict(os.environ))
    shown = ", ".join(f"{k}={v or '(the library chooses)'}" for k, v in path.items())
    return (
        f"CPU {platform.machine()}, best instruction set {best_isa(cpu_flags())}; Whisper runs "
        f"with {shown or 'the library choosing (no AVX2 here)'}"
    )


def main() -> int:
    """``python -m assistant.speech.cpu``: print ``isa_report``, then load Whisper with
    CTranslate2's log on, so that the library says itself which path it took (``.ci/run``)."""
    print(isa_report(), flush=True)
    pin_ctranslate2()
    import ctranslate2

    from assistant.speech.whisper import WhisperRecognizer

    ctranslate2.set_log_level(logging.INFO)
    WhisperRecognizer(["stop"])
    ctranslate2.set_log_level(logging.WARNING)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
