"""The command-line tool, run as a user would (python -m directik)."""

import subprocess
import sys

import numpy as np
import pytest

import directik
from conftest import DATA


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
    T = directik.robots.load("puma560").fk(np.array(q))
    out = run("fk", "puma560", *map(str, q))
    assert out.returncode == 0, out.stderr
    values = [float(v) for v in out.stdout.split()]
    assert len(values) == 7  # x y z qx qy qz qw, nothing else: the format solve --target reads
    np.testing.assert_allclose(values[:3], T[:3, 3], rtol=0, atol=1e-15)
    # the quaternion rebuilds the rotation: by Rodrigues' formula from its axis and angle
    qv, w = np.array(values[3:6]), values[6]
    assert w >= 0 and abs(np.linalg.norm(values[3:]) - 1) < 1e-15
    angle = 2 * np.arctan2(np.linalg.norm(qv), w)
    K = np.array([[0, -qv[2], qv[1]], [qv[2], 0, -qv[0]], [-qv[1], qv[0], 0]]) / np.linalg.norm(qv)
    np.testing.assert_allclose(np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K, T[:3, :3], atol=1e-15)
    out = run("fk", "puma560", "--matrix", *map(str, q))
    rows = [list(map(float, l.split())) for l in out.stdout.splitlines()]
    np.testing.assert_allclose(rows, T, atol=1e-6)


def test_fk_wrong_joint_count_is_a_clear_error():
    out = run("fk", "puma560", "0", "0")
    assert out.returncode == 2
    assert "expected 6 joint values for puma560, got 2" in out.stderr


def test_unknown_robot_is_a_clear_error():
    out = run("fk", "r2d2", "0")
    assert out.returncode == 2
    assert "got 'r2d2'" in out.stderr


URDF = DATA / "urdf" / "ur5_robot.urdf"


def test_version():
    out = run("--version")
    assert out.returncode == 0
    assert out.stdout.strip() == f"directik {directik.__version__}"


@pytest.mark.parametrize("q", [[0.1, -1.2, 1.5, -1.9, -1.57, 0.2], [3.0, -2.5, 2.8, 3.1, -3.0, 3.1]])
def test_fk_output_round_trips_through_solve_target(q):
    """directik solve ROBOT --target $(directik fk ROBOT q...) solves the pose fk printed."""
    fk = run("fk", "ur5", *map(str, q))
    assert fk.returncode == 0, fk.stderr
    target = fk.stdout.split()
    out = run("solve", "ur5", "--target", *target, "--tolerance", "1e-9", "--max-time", "1")
    assert out.returncode == 0, out.stdout + out.stderr
    assert "solved 1/1" in out.stdout
    line = next(l for l in out.stdout.splitlines() if l.startswith("q = "))
    q_found = np.array(line[len("q = ["):-1].split(), dtype=float)
    robot = directik.robots.load("ur5")
    # the solution reaches the pose fk printed (to the printed precision of q, 6 decimals)
    np.testing.assert_allclose(robot.fk(q_found), robot.fk(np.array(q)), atol=1e-5)


def test_fk_and_solve_from_a_urdf_file():
    robot = directik.Robot.from_urdf(str(URDF), "base_link", "tool0")
    q = [0.3, -1.1, 1.4, -1.6, -1.4, 0.5]
    out = run("fk", str(URDF), "--base", "base_link", "--tip", "tool0", *map(str, q))
    assert out.returncode == 0, out.stderr
    values = np.array(out.stdout.split(), dtype=float)
    np.testing.assert_allclose(values[:3], robot.fk(np.array(q))[:3, 3], rtol=0, atol=1e-15)
    out = run("solve", str(URDF), "--base", "base_link", "--tip", "tool0", "--count", "4", "--rng-seed", "2")
    assert out.returncode == 0, out.stdout + out.stderr
    assert out.stdout.count("Converged") == 4 and "solved 4/4" in out.stdout
    out = run("solve", str(URDF), "--base", "base_link", "--tip", "tool0", "--target", *out_fk(robot, q))
    assert out.returncode == 0 and "solved 1/1" in out.stdout, out.stdout + out.stderr


def out_fk(robot, q):
    """x y z qx qy qz qw of robot.fk(q), computed here (Robot.fk + directik.pose's inverse)."""
    from directik.pose import quat_xyzw

    T = robot.fk(np.array(q))
    return [repr(float(v)) for v in (*T[:3, 3], *quat_xyzw(T[:3, :3]))]


def test_fk_from_a_model_file():
    q = [0.1, -0.2, 0.3, 0.4, -0.5, 0.6]
    out = run("fk", str(DATA / "robots" / "puma560.json"), *map(str, q))
    assert out.returncode == 0, out.stderr
    values = np.array(out.stdout.split(), dtype=float)
    np.testing.assert_allclose(values[:3], directik.robots.load("puma560").fk(np.array(q))[:3, 3], atol=1e-15)


@pytest.mark.parametrize("args,message", [
    (["fk", str(URDF), "0"], "got leaves ['base', 'ee_link', 'tool0']"),
    (["fk", str(URDF), "--base", "base_link", "--tip", "nowhere", "0"], "nowhere"),
    (["fk", "missing.urdf", "--base", "a", "--tip", "b", "0"], "expected an existing URDF file, got 'missing.urdf'"),
    (["fk", "puma560", "--base", "a", "0"], "--base/--tip: only for a URDF file"),
    (["fk", "missing.json", "0"], "expected an existing model file"),
    (["solve", "r2d2"], "expected a bundled robot (one of"),
])
def test_robot_argument_errors(args, message):
    out = run(*args)
    assert out.returncode == 2
    assert message in out.stderr, out.stderr


def test_bench_runs_the_protocol_for_directik():
    out = run("bench", "--robots", "puma560,planar3r", "--count", "5")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert "peer protocol" in lines[0] and "5 targets per robot" in lines[0]
    for name in ("puma560", "planar3r"):
        row = next(l for l in lines if l.startswith(name + " ")).split()
        rate = float(row[1].rstrip("%"))
        assert 0.0 <= rate <= 100.0 and float(row[2]) > 0 and float(row[3]) > 0
    out = run("bench", "--robots", "r2d2")
    assert out.returncode == 2 and "expected a bundled robot" in out.stderr


def test_xacro_file_gets_the_xacro_message(tmp_path):
    path = tmp_path / "arm.urdf.xacro"
    path.write_text("<robot/>")
    out = run("fk", str(path), "0")
    assert out.returncode == 2
    assert "xacro" in out.stderr and "expand it to a URDF" in out.stderr, out.stderr


def test_solve_header_names_dof_joints_and_tolerance():
    out = run("solve", str(DATA / "urdf" / "panda.urdf"), "--base", "panda_link0", "--tip", "panda_link8",
              "--count", "1", "--tolerance", "1e-7")
    header = out.stdout.splitlines()[0]
    assert "7 joints (panda_joint1, panda_joint2" in header and "tolerance 1e-07" in header, header
    assert "20 ms per target" in header, header


def test_ctrl_c_exits_130_with_one_line():
    import signal
    import time

    # Long single solves (an unreachable target, no clock budget to speak of) so that SIGINT lands
    # inside a solve, not between solves.
    proc = subprocess.Popen([sys.executable, "-m", "directik", "solve", "puma560", "--count", "100000",
                             "--max-time", "1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().startswith("puma560")  # the header: the solves have started
        time.sleep(0.3)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert err.strip() == "directik: interrupted", err


def test_reach_checks_optional_dependencies_before_computing(tmp_path, monkeypatch, capsys):
    from directik import cli

    # A missing module: importing it raises ImportError (None in sys.modules means "not importable").
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    solved = []
    monkeypatch.setattr("directik.reach.reachability_map", lambda *a, **k: solved.append(1))
    assert cli.main(["reach", "planar3r", "--plot", str(tmp_path / "m.png")]) == 2
    assert "--plot: needs matplotlib" in capsys.readouterr().err
    monkeypatch.setitem(sys.modules, "tqdm", None)
    assert cli.main(["reach", "planar3r", "--progress"]) == 2
    assert "--progress: needs tqdm" in capsys.readouterr().err
    assert solved == []  # refused before the map was computed
