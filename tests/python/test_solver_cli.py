"""`directik solve`: random targets, one target by joint values or by pose, and errors."""

import pytest

from directik.cli import main


def test_solve_random_targets(capsys):
    assert main(["solve", "puma560", "--count", "5", "--rng-seed", "3"]) == 0
    out = capsys.readouterr().out
    assert out.count("Converged") == 5
    assert "solved 5/5 (100.0%)" in out and "median" in out


def test_solve_one_target_from_q(capsys):
    assert main(["solve", "ur5", "--q", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6"]) == 0
    out = capsys.readouterr().out
    assert "solved 1/1" in out and "q = [" in out


def test_solve_unreachable_pose_target_reports_failure(capsys):
    assert main(["solve", "planar3r", "--target", "9", "0", "0", "0", "0", "0", "1", "--max-time", "0.005"]) == 1
    assert "solved 0/1" in capsys.readouterr().out


@pytest.mark.parametrize("argv", [["solve", "ur5", "--q", "0.1"], ["solve", "ur5", "--count", "0"],
                                  ["solve", "ur5", "--target", "0", "0", "0", "0", "0", "0", "0"]])
def test_solve_bad_arguments(argv, capsys):
    assert main(argv) == 2
    assert "error" in capsys.readouterr().err
