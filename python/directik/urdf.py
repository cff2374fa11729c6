"""URDF loader: the serial chain between two links, in the one model representation.

The loader is the C++ `directik::load_urdf` (<directik/urdf.hpp>), shared by C++ and Python
users: each moving URDF joint (revolute, continuous, prismatic) becomes one `Link` whose fixed
transform is (everything since the previous joint) · origin · R_axis, where R_axis turns local
z onto the joint axis; fixed joints fold into the neighbouring transforms and their links'
inertials merge into the moving body they are rigidly attached to. See `Robot.from_urdf`.
"""

from __future__ import annotations

import os
from typing import Union

from ._core import Robot as _CoreRobot
from ._core import load_urdf as _load_urdf

__all__ = ["load_urdf"]


def load_urdf(path_or_xml: Union[str, "os.PathLike[str]"], base_link: str, tip_link: str) -> _CoreRobot:
    """The robot (the `directik._core.Robot` base) of the chain base_link -> tip_link (path or XML text; see `Robot.from_urdf`)."""
    if isinstance(path_or_xml, os.PathLike):
        path_or_xml = os.fspath(path_or_xml)
    if not isinstance(path_or_xml, str):
        raise TypeError(f"URDF: expected a path or XML text (str or os.PathLike), got {type(path_or_xml).__name__}")
    for role, name in (("base_link", base_link), ("tip_link", tip_link)):
        if not isinstance(name, str):
            raise TypeError(f"URDF {role}: expected a link name (str), got {type(name).__name__}")
    return _load_urdf(path_or_xml, base_link, tip_link)
