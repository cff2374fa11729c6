"""The command-line tool, run as a user would (python -m directik)."""

import subprocess
import sys

import numpy as np

import directik


def run(*args):
    return subprocess.run([sys.executable, "-m", "directik", *args], capture_output=True, text=True, timeout=120)


def test_robots_lists_every_bundled_model_with_dof():
    out = run("robots")
    assert out.returncode == 0, out.stderr
    for name in directik.robots.names():
        line = next(l for l in out.stdout.splitlines() if l.startswith(name + " "))
        assert int(line.split()[1]) == directik.robots.load(name).dof


def test_fk_prints_the_flange_pose():
    q = [0.1, -0.2, 0.3, 0.4, -0.5, 0.6]
    out = run("fk", "puma560", *map(str, q))
    assert out.returncode == 0, out.stderr
    rows = [list(map(float, l.split())) for l in out.stdout.splitlines()[1:5]]
    np.testing.assert_allclose(rows, directik.robots.load("puma560").fk(np.array(q)), atol=1e-6)


def test_fk_wrong_joint_count_is_a_clear_error():
    out = run("fk", "puma560", "0", "0")
    assert out.returncode == 2
    assert "expected 6 joint values for puma560, got 2" in out.stderr


def test_unknown_robot_is_a_clear_error():
    out = run("fk", "r2d2", "0")
    assert out.returncode == 2
    assert "got 'r2d2'" in out.stderr
