"""Bundled robots (directik model files shipped inside the package).

>>> import directik
>>> directik.robots.names()[:3]
['kuka_iiwa14', 'panda', 'planar3r']
>>> directik.robots.load("puma560").dof
6
"""

from __future__ import annotations

from importlib import resources

from .._core import InvalidArgumentError


def names() -> list[str]:
    """Sorted names of the bundled robots."""
    return sorted(p.name[:-5] for p in resources.files(__name__).iterdir() if p.name.endswith(".json"))


def path(name: str):
    """Filesystem path of a bundled model file."""
    available = names()
    if name not in available:
        raise InvalidArgumentError(f"bundled robot: expected one of {available}, got {name!r}")
    return resources.files(__name__).joinpath(f"{name}.json")


def load(name: str):
    """Load a bundled robot by name (see `names()`); returns a `directik.Robot`."""
    from ..robot import Robot

    with resources.as_file(path(name)) as p:
        return Robot.from_file(p)
