"""The enums are native Python enums (enum.Enum): members by name, identity, pickling, and
the strings the keyword options accept."""

import enum
import pickle

import pytest

import directik
from directik import InvalidArgumentError

ENUMS = [directik.JointType, directik.DHConvention, directik.Pattern, directik.Decision, directik.ErrorFunction,
         directik.SearchStep, directik.Strategy, directik.Objective, directik.JointScaling, directik.Status,
         directik.Task.Kind]


@pytest.mark.parametrize("cls", ENUMS, ids=lambda c: c.__qualname__)
def test_native_enum(cls):
    assert issubclass(cls, enum.Enum)
    members = list(cls)
    assert len(members) >= 2 and len(set(m.value for m in members)) == len(members)
    for m in members:
        assert cls[m.name] is m and cls(m.value) is m
        assert pickle.loads(pickle.dumps(m)) is m
        assert m.name in cls.__doc__  # the class doc lists every member
        assert m.__doc__ and m.__doc__ != cls.__doc__  # and each member has its own


def test_enum_values_cross_the_binding_both_ways():
    robot = directik.robots.load("puma560")
    assert all(t is directik.JointType.Revolute for t in robot.joint_types)
    opts = directik.SolverOptions()
    opts.pattern = directik.Pattern.Simple
    assert opts.pattern is directik.Pattern.Simple
    res = directik.solve(robot, robot.fk(robot.mid_configuration()))
    assert res.status is directik.Status.Converged
    with pytest.raises(TypeError):
        opts.pattern = 1  # an int is not a Pattern (native enums do not convert from int)


def test_option_strings_name_the_members():
    solver = directik.Solver(directik.robots.load("ur5"), pattern="exact_coordinate", search_step="secant",
                             error_function="squared", strategy="annealing", objective="none")
    o = solver.options
    assert (o.pattern, o.search_step, o.error_function, o.strategy, o.objective) == (
        directik.Pattern.ExactCoordinate, directik.SearchStep.Secant, directik.ErrorFunction.Squared,
        directik.Strategy.Annealing, directik.Objective.First)
    with pytest.raises(InvalidArgumentError, match="expected one of Simple, Factorial"):
        directik.Solver(directik.robots.load("ur5"), pattern="spiral")
