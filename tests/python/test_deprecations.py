"""Names kept for one release after a rename: each old spelling still works, warns with a
DeprecationWarning that names the new one, and does exactly what the new name does."""

import subprocess
import sys

import numpy as np
import pytest

import directik
from directik import InvalidArgumentError


def test_model_is_now_robot():
    with pytest.warns(DeprecationWarning, match=r"directik\.Model is now directik\.Robot"):
        cls = directik.Model
    assert cls is directik.Robot
    assert "Model" not in directik.__all__


def test_unknown_module_attribute_still_raises():
    # Negative control for the module __getattr__ that serves the old names.
    with pytest.raises(AttributeError, match="no attribute 'Modle'"):
        directik.Modle  # noqa: B018


@pytest.mark.parametrize("old, new, value", [("error", "error_function", directik.ErrorFunction.SumXYZAngles),
                                             ("restarts", "max_restarts", 7)])
def test_solver_options_old_attribute_names(old, new, value):
    opts = directik.SolverOptions()
    with pytest.warns(DeprecationWarning, match=f"SolverOptions.{old} is now SolverOptions.{new}"):
        setattr(opts, old, value)
    assert getattr(opts, new) == value
    with pytest.warns(DeprecationWarning):
        assert getattr(opts, old) == value


def test_old_option_keywords_give_the_same_solve(puma):
    T = puma.fk(np.full(6, 0.4))
    new = directik.solve(puma, T, max_restarts=3, error_function="squared", max_time=0.05)
    with pytest.warns(DeprecationWarning) as caught:
        old = directik.solve(puma, T, restarts=3, error="squared", max_time=0.05)
    messages = sorted(str(w.message) for w in caught)
    assert messages[0].startswith("option 'error' is now 'error_function'")
    assert messages[1].startswith("option 'restarts' is now 'max_restarts'")
    assert old.success and new.success
    np.testing.assert_array_equal(old.q, new.q)
    with pytest.warns(DeprecationWarning, match="option 'error' is now 'error_function'"):
        solver = directik.Solver(puma, error="sum_xyz_angles", pattern="simple")
    assert solver.options.error_function == directik.ErrorFunction.SumXYZAngles


def test_old_and_new_spelling_together_are_refused(puma):
    with pytest.warns(DeprecationWarning), pytest.raises(InvalidArgumentError, match="same option"):
        directik.Solver(puma, restarts=3, max_restarts=4)


def test_old_option_keywords_in_solve_all_and_reachability_map(puma):
    T = puma.fk(np.full(6, 0.4))
    with pytest.warns(DeprecationWarning, match="option 'restarts'"):
        sols = directik.solve_all(puma, T, restarts=0, max_time=0.02)
    assert len(sols) >= 1
    robot = puma
    with pytest.warns(DeprecationWarning, match="option 'restarts'"):
        m = directik.reachability_map(robot, resolution=0.5, orientations=2, restarts=2, threads=1)
    assert m.solve_options["max_restarts"] == 2 and "restarts" not in m.solve_options


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "directik", *args], capture_output=True, text=True, timeout=120)


def test_cli_seed_is_now_rng_seed():
    old = _cli("solve", "puma560", "--count", "3", "--seed", "5")
    new = _cli("solve", "puma560", "--count", "3", "--rng-seed", "5")
    assert old.returncode == 0 and new.returncode == 0, old.stderr + new.stderr
    assert "--seed is deprecated" in old.stderr and "--rng-seed" in old.stderr
    assert "deprecated" not in new.stderr
    other = _cli("solve", "puma560", "--count", "3", "--rng-seed", "6")

    def rows(out):  # index, status, position and orientation error (the times differ)
        return [line.split()[:4] for line in out.splitlines() if line.strip()[:1].isdigit()]

    assert len(rows(new.stdout)) == 3
    assert rows(old.stdout) == rows(new.stdout)
    assert rows(other.stdout) != rows(new.stdout)  # negative control: the seed does change the run
