"""Every entry point that takes a robot refuses None and non-robots with an exception.

Each call runs in a child interpreter: before the null checks, ``solve_batch(None, ...)`` and
``solve_path(None, ...)`` dereferenced a null robot and killed the interpreter (SIGSEGV), which
a try/except in this process could not have reported."""

import subprocess
import sys
import textwrap

import pytest

# name -> call, with BAD standing for the argument where a robot is expected.
CALLS = {
    "Solver": "directik.Solver(BAD)",
    "solve": "directik.solve(BAD, np.eye(4))",
    "solve_batch": "directik.solve_batch(BAD, np.eye(4)[None])",
    "solve_path": "directik.solve_path(BAD, np.eye(4)[None], np.zeros(6))",
    "_core.Solver": "directik._core.Solver(BAD)",
    "_core.solve_batch": "directik._core.solve_batch(BAD, directik.SolverOptions(), np.eye(4)[None])",
    "_core.solve_batch with seeds": (
        "directik._core.solve_batch(BAD, directik.SolverOptions(), np.eye(4)[None], np.zeros((1, 6)))"
    ),
    "_core.solve_path": "directik._core.solve_path(BAD, directik.SolverOptions(), np.eye(4)[None], np.zeros(6), 0.5)",
    "rates.min_joint_speed": "directik.rates.min_joint_speed(BAD, np.zeros(6), np.zeros(6))",
    "rates.min_kinetic_energy": "directik.rates.min_kinetic_energy(BAD, np.zeros(6), np.zeros(6))",
    "rates.min_joint_acceleration": "directik.rates.min_joint_acceleration(BAD, np.zeros(6), np.zeros(6), np.zeros(6))",
    "rates.min_joint_torque": "directik.rates.min_joint_torque(BAD, np.zeros(6), np.zeros(6), np.zeros(6))",
    "Robot.fk": "directik.Robot.fk(BAD, np.zeros(6))",
    "Robot.jacobian": "directik.Robot.jacobian(BAD, np.zeros(6))",
    "Robot.inverse_dynamics": "directik.Robot.inverse_dynamics(BAD, np.zeros(6), np.zeros(6), np.zeros(6))",
    "Robot.mass_matrix": "directik.Robot.mass_matrix(BAD, np.zeros(6))",
}


def _run(call: str, bad: str) -> tuple:
    code = textwrap.dedent(
        f"""
        import numpy as np, directik
        BAD = {bad}
        try:
            {call}
        except Exception as exc:
            print(type(exc).__name__, isinstance(exc, (TypeError, ValueError)))
            print(exc)
        else:
            print("no exception")
        """
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


@pytest.mark.parametrize("bad", ["None", "'puma560'", "42"])
@pytest.mark.parametrize("name", sorted(CALLS))
def test_non_robot_raises_instead_of_crashing(name, bad):
    rc, out, err = _run(CALLS[name], bad)
    assert rc == 0, f"{name}({bad}) killed the interpreter (exit {rc}): {err[-500:]}"
    first, _, message = out.partition("\n")
    assert first.endswith(" True"), f"{name}({bad}): expected TypeError or ValueError, got {out!r}"
    assert "expected" in message or "incompatible" in message, message


@pytest.mark.parametrize("entry", ["Solver", "solve", "solve_batch", "solve_path"])
def test_public_entry_points_name_the_expected_and_actual_type(entry):
    rc, out, _ = _run(CALLS[entry], "'puma560'")
    assert rc == 0
    assert out.startswith("TypeError True\n")
    assert f"{entry}: expected a directik.Robot, got str ('puma560')" in out
    assert "directik.robots.load('puma560')" in out
    rc, out, _ = _run(CALLS[entry], "None")
    assert out.startswith("TypeError True\n") and "got NoneType (None)" in out


@pytest.mark.parametrize("entry", ["_core.Solver", "_core.solve_batch", "_core.solve_batch with seeds", "_core.solve_path"])
def test_core_entry_points_refuse_a_null_robot(entry):
    rc, out, _ = _run(CALLS[entry], "None")
    assert rc == 0
    assert out.startswith("InvalidArgumentError True\n"), out
    assert "expected a robot, got" in out
