"""scripts/fuzz.py, the mutation fuzzer of the input surfaces (URDFs, model files, tampered
pickles, state-less objects), run with a short fixed budget: no case may crash the process, hang,
or raise anything but a documented directik exception. Its self-test comes first: a case that
crashes, one that hangs and one that raises a foreign exception must each be reported as such,
or a clean run would prove nothing.

The longer run quoted in the notes: ``python3 scripts/fuzz.py --cases 2000``.
"""

import pathlib
import subprocess
import sys

import pytest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "fuzz.py"


def fuzz(*args, timeout=900):
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True, timeout=timeout)


def test_self_test_reports_crash_hang_and_foreign_exception():
    out = fuzz("--self-test")
    assert out.returncode == 0, out.stdout + out.stderr
    assert "'crash': 1, 'hang': 1, 'foreign': 1, 'refused': 1, 'ok': 1" in out.stdout, out.stdout


@pytest.mark.parametrize("kind", ["urdf", "model", "pickle", "new"])
def test_short_fuzz_run_finds_nothing(kind, tmp_path):
    out = fuzz("--kinds", kind, "--cases", "150", "--seed", "7", "--timeout", "30", "--out", str(tmp_path))
    assert out.returncode == 0, out.stdout[-4000:] + out.stderr[-2000:]
    assert "150 cases, 0 findings" in out.stdout, out.stdout[-2000:]
