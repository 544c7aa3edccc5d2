"""Whisper runs one code path on every x86-64 CPU with AVX2 (issue 29)."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from assistant.speech import cpu


def test_the_path_is_pinned_only_where_the_environment_is_silent(monkeypatch):
    monkeypatch.setattr(cpu, "cpu_flags", lambda: frozenset({"avx", "avx2"}))
    monkeypatch.setattr(cpu.platform, "machine", lambda: "x86_64")
    env = {"CT2_FORCE_CPU_ISA": "AVX"}
    assert cpu.pin_ctranslate2(env) == {
        "CT2_FORCE_CPU_ISA": "AVX",
        "CT2_USE_MKL": "0",
        "ONEDNN_MAX_CPU_ISA": "AVX2",
    }
    assert env["CT2_USE_MKL"] == "0"


def test_a_cpu_without_avx2_keeps_the_librarys_choice(monkeypatch):
    monkeypatch.setattr(cpu, "cpu_flags", lambda: frozenset({"sse4_2", "avx"}))
    env: dict[str, str] = {}
    assert cpu.pin_ctranslate2(env) == {} and env == {}


def test_the_best_instruction_set_is_read_from_the_flags(tmp_path):
    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nflags\t\t: fpu sse avx avx2 avx512f avx512bw avx512vl "
                    "avx512dq\n")  # fmt: skip
    flags = cpu.cpu_flags(info)
    assert cpu.best_isa(flags) == "AVX512"
    assert cpu.best_isa(flags - {"avx512bw"}) == "AVX2"
    assert cpu.cpu_flags(tmp_path / "missing") == frozenset()


@pytest.mark.skipif("avx2" not in cpu.cpu_flags(), reason="the pin applies to CPUs with AVX2")
def test_ctranslate2_itself_says_it_took_the_pinned_path():
    env = {k: v for k, v in os.environ.items() if k not in cpu.PINNED}
    out = subprocess.run([sys.executable, "-m", "assistant.speech.cpu"], capture_output=True,
                         text=True, env=env, timeout=120)  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "Whisper runs with CT2_FORCE_CPU_ISA=AVX2" in out.stdout
    assert "Selected ISA: AVX2" in out.stderr and "Use Intel MKL: false" in out.stderr
    assert "GEMM_S8 backend: DNNL" in out.stderr
