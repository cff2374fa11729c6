"""One name per concept: the spellings settled for 0.1.0 are the only ones (CHANGELOG.md). Each
check fails while an old spelling still works, and each has a control showing that the current
spelling does."""

import importlib
import pathlib

import numpy as np
import pytest

import directik
from directik import InvalidArgumentError
from directik.cli import main

DATA = pathlib.Path(__file__).resolve().parents[1] / "data"


def test_the_robot_class_has_one_name():
    assert directik.Robot.__name__ == "Robot"
    with pytest.raises(AttributeError, match="Model"):
        directik.Model  # noqa: B018


@pytest.mark.parametrize("old, new", [("error", "error_function"), ("restarts", "max_restarts")])
def test_solver_options_have_one_name_each(puma, old, new):
    opts = directik.SolverOptions()
    assert hasattr(opts, new)
    assert not hasattr(opts, old)
    assert old not in opts.__getstate__() and new in opts.__getstate__()
    target = puma.fk(np.full(6, 0.3))
    value = directik.ErrorFunction.Squared if new == "error_function" else 3
    assert directik.solve(puma, target, **{new: value}).success
    for call in (lambda: directik.solve(puma, target, **{old: value}),
                 lambda: directik.Solver(puma, **{old: value}),
                 lambda: directik.solve_all(puma, target, **{old: value}),
                 lambda: directik.reachability_map(puma, resolution=1.0, orientations=1, **{old: value})):
        with pytest.raises(InvalidArgumentError, match=f"unknown option '{old}'"):
            call()


def test_a_pickled_option_state_with_an_old_name_is_refused():
    state = directik.SolverOptions().__getstate__()
    state["restarts"] = state.pop("max_restarts")
    fresh = directik.SolverOptions.__new__(directik.SolverOptions)
    with pytest.raises(InvalidArgumentError, match="unknown field 'restarts'"):
        fresh.__setstate__(state)


def test_each_loader_has_one_spelling():
    robot = directik.Robot.from_urdf(DATA / "urdf" / "ur5_robot.urdf", "base_link", "tool0")
    assert robot.dof == 6
    assert directik.Robot.from_file(DATA / "robots" / "puma560.json").dof == 6
    assert importlib.import_module("directik.model_file").read_model_file(DATA / "robots" / "puma560.json")[0] == "modified"
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("directik.urdf")
    for old in ("load_urdf", "load_model_file"):
        assert not hasattr(directik._core, old)
    f = directik._core.read_model_file(str(DATA / "robots" / "puma560.json"))
    assert f.robot().dof == 6 and not hasattr(f, "model")


def test_the_robot_keyword_is_robot(puma):
    copy = directik._core.Robot(robot=puma)
    assert copy.dof == puma.dof
    opts = directik.SolverOptions()
    assert directik._core.Solver(robot=puma, options=opts).solve(puma.fk(np.full(6, 0.3))).success
    with pytest.raises(TypeError):
        directik._core.Solver(model=puma, options=opts)
    q = np.full(6, 0.3)
    assert directik._core.min_joint_speed(robot=puma, q=q, xd=np.ones(6), damping=0.0).shape == (6,)
    with pytest.raises(TypeError):
        directik._core.min_joint_speed(model=puma, q=q, xd=np.ones(6), damping=0.0)


def test_cli_seeds_with_rng_seed_only(capsys):
    assert main(["solve", "planar3r", "--count", "2", "--rng-seed", "1"]) == 0
    capsys.readouterr()
    with pytest.raises(SystemExit) as exc:
        main(["solve", "planar3r", "--count", "2", "--seed", "1"])
    assert exc.value.code == 2
    assert "unrecognized arguments: --seed" in capsys.readouterr().err
