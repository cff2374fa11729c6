"""`Robot`: the class users hold, with its loaders.

All loaders produce the one representation of `directik._core.Robot` (a chain of links,
each a fixed transform followed by a joint motion about/along local z); nothing
downstream knows which loader was used.
"""

from __future__ import annotations

import os
from typing import Iterable, Optional, Sequence, Union

import numpy as np

from ._convert import real_array
from ._core import Robot as _CoreRobot
from ._core import DHConvention, DHRow, InvalidArgumentError, JointType, inertias_to_link_frames, links_from_dh

PathOrStr = Union[str, "os.PathLike[str]"]


def _joint_type(value: object, where: str) -> JointType:
    if isinstance(value, JointType):
        return value
    if isinstance(value, str) and value.upper() in ("R", "REVOLUTE"):
        return JointType.Revolute
    if isinstance(value, str) and value.upper() in ("P", "PRISMATIC"):
        return JointType.Prismatic
    raise InvalidArgumentError(f"{where}: expected joint type 'R' or 'P', got {value!r}")


def _dh_rows(rows: Iterable[Sequence[object]]) -> list[DHRow]:
    out = []
    for i, row in enumerate(rows):
        where = f"DH row {i + 1}"
        if isinstance(row, DHRow):
            out.append(row)
            continue
        if len(row) not in (4, 5):
            raise InvalidArgumentError(
                f"{where}: expected (a, alpha, d, theta_offset[, 'R'|'P']), got {len(row)} entries"
            )
        values = real_array(list(row[:4]), f"{where} (a, alpha, d, theta_offset)", "4 real numbers")
        a, alpha, d, offset = (float(v) for v in values)
        kind = _joint_type(row[4], where) if len(row) == 5 else JointType.Revolute
        out.append(DHRow(a, alpha, d, offset, kind))
    if not out:
        raise InvalidArgumentError("DH table: expected at least 1 row, got 0")
    return out


class Robot(_CoreRobot):
    """A serial robot: kinematic chain, joint limits, base/tool transforms, gravity and
    optional link inertias. Immutable; share it freely between threads.

    Construct it with a loader: `from_modified_dh`, `from_standard_dh`, `from_urdf`,
    `from_file`, or `directik.robots.load(name)` for a bundled robot.
    """

    def __repr__(self) -> str:
        kinds = "".join("R" if t == JointType.Revolute else "P" for t in self.joint_types)
        return f"Robot(name={self.name!r}, dof={self.dof}, joints={kinds!r})"

    @classmethod
    def _from_dh(cls, rows, convention, lower, upper, base, tool, name, gravity, inertias):
        dh_rows = _dh_rows(rows)
        links, tail = links_from_dh(dh_rows, convention)
        if inertias is not None:
            inertias = inertias_to_link_frames(dh_rows, convention, list(inertias))
        tool_m = np.eye(4) if tool is None else real_array(tool, "tool transform",
                                                           "a (4, 4) array of real numbers")
        if tool_m.shape != (4, 4):
            raise InvalidArgumentError(f"tool transform: expected shape (4, 4), got {tool_m.shape}")
        return cls(
            links,
            lower,
            upper,
            base=base,
            tool=tail @ tool_m,
            gravity=gravity,
            inertias=inertias,
            name=name or "robot",
        )

    @classmethod
    def from_modified_dh(
        cls,
        rows: Iterable[Sequence[object]],
        lower: Optional[Sequence[float]] = None,
        upper: Optional[Sequence[float]] = None,
        base: Optional[np.ndarray] = None,
        tool: Optional[np.ndarray] = None,
        name: Optional[str] = None,
        *,
        gravity: Optional[Sequence[float]] = None,
        inertias: Optional[list] = None,
    ) -> "Robot":
        """Robot from Craig's modified DH table (C++: `directik::Robot::from_modified_dh`).

        Parameters
        ----------
        rows : sequence of (a, alpha, d, theta_offset, "R"|"P")
            Row i holds a_{i-1}, alpha_{i-1}, d_i, theta_offset_i;
            A_i = RotX(alpha) TransX(a) RotZ(theta) TransZ(d). Revolute: theta = q + offset;
            prismatic: d_i = q + d.
        lower, upper : (n,) arrays, optional
            Joint limits (rad / m). None (or +-inf) means unlimited; a revolute joint with
            neither limit is continuous (wraps to (-pi, pi]).
        base, tool : (4, 4) arrays, optional
            world_T_frame0 and frame_n_T_flange.
        name : str, optional
        gravity : (3,) array, optional
            World-frame gravity, default (0, 0, -9.81).
        inertias : list[Inertia], optional
            Link inertias in Craig's frames i.

        Raises
        ------
        InvalidArgumentError
            Malformed rows, limits or transforms.
        """
        return cls._from_dh(rows, DHConvention.Modified, lower, upper, base, tool, name, gravity, inertias)

    @classmethod
    def from_standard_dh(
        cls,
        rows: Iterable[Sequence[object]],
        lower: Optional[Sequence[float]] = None,
        upper: Optional[Sequence[float]] = None,
        base: Optional[np.ndarray] = None,
        tool: Optional[np.ndarray] = None,
        name: Optional[str] = None,
        *,
        gravity: Optional[Sequence[float]] = None,
        inertias: Optional[list] = None,
    ) -> "Robot":
        """Robot from a standard (distal) DH table (C++: `directik::Robot::from_standard_dh`).

        Parameters
        ----------
        rows : sequence of (a, alpha, d, theta_offset, "R"|"P")
            Row i holds a_i, alpha_i, d_i, theta_offset_i;
            A_i = RotZ(theta) TransZ(d) TransX(a) RotX(alpha).
        lower, upper, base, tool, name, gravity
            As in `from_modified_dh`; tool is relative to the distal frame n.
        inertias : list[Inertia], optional
            Link inertias in the distal frames i (as robotics-toolbox's DHRobot gives them);
            stored in the robot's link frames.

        Raises
        ------
        InvalidArgumentError
            Malformed rows, limits or transforms.
        """
        return cls._from_dh(rows, DHConvention.Standard, lower, upper, base, tool, name, gravity, inertias)

    def with_collision_shapes(self, body: Union[int, str], shapes: Sequence[object]) -> "Robot":
        """A copy of this robot whose body `body` has these shapes; this robot is unchanged
        (C++: `Robot::with_collision_shapes`).

        Parameters
        ----------
        body : int or str
            Body index (0 = base, frame ``link_frames(q)[0]``; i = moved by link i, frame
            ``link_frames(q)[i]``) or its name (`body_names`).
        shapes : sequence of Sphere, Capsule, Cylinder or Box
            In that body's frame.

        Raises
        ------
        InvalidArgumentError
            Unknown body, or a HalfSpace (obstacles go into a Scene).
        TypeError
            An entry that is not a shape.
        """
        return type(self)(super().with_collision_shapes(body, shapes))

    def with_disabled_collisions(self, pairs: Iterable[Sequence[Union[int, str]]]) -> "Robot":
        """A copy of this robot with these body pairs (indices or names) excluded from
        self-collision, replacing the disabled pairs it had; adjacent bodies are never checked
        (C++: `Robot::with_disabled_collisions`).

        Raises
        ------
        InvalidArgumentError
            Unknown body or a pair that is not two bodies.
        """
        return type(self)(super().with_disabled_collisions(pairs))

    @classmethod
    def from_urdf(cls, path_or_xml: Union[PathOrStr, str], base_link: Optional[str] = None,
                  tip_link: Optional[str] = None, srdf: Optional[Union[PathOrStr, str]] = None) -> "Robot":
        """Robot from the serial chain of a URDF between two links (the C++ loader
        `directik::Robot::from_urdf`, shared by C++ and Python).

        Fixed joints are folded into the neighbouring transforms (and their links'
        inertials merged into the moving body); revolute, continuous and prismatic joints
        with arbitrary axes are supported; limits and inertials are read.

        Collision geometry (`collision_shapes`, one entry per body: the base link, then the
        link each moving joint moves; links attached by fixed joints keep their shapes in that
        body's frame): ``<sphere>``, ``<box>``, ``<cylinder>`` and ``<capsule radius length>``
        exactly; an STL ``<mesh>`` (binary or ASCII, ``scale`` applied; filenames relative to the
        URDF's folder, ``package://`` searched for upwards from it) as the smallest sphere,
        oriented box or capsule containing every vertex, with a ModelWarning. A mesh in another
        format, or one not found, does not stop the load: `collision_problem` names the link and
        what to do, and `distance` / `in_collision` raise MissingDataError with it.

        Parameters
        ----------
        path_or_xml : str or PathLike
            A file path, or the URDF XML text itself.
        base_link, tip_link : str, optional
            The chain runs from base_link (world frame) to tip_link (flange). base_link
            defaults to the root link (the one link that is no joint's child), tip_link to
            the leaf link below base_link when there is exactly one.
        srdf : str or PathLike, optional
            An SRDF file or its XML text: its ``<disable_collisions link1= link2=>`` pairs
            (MoveIt's convention) are excluded from self-collision.

        Raises
        ------
        InvalidArgumentError
            Malformed XML, entity declarations or an external DTD, xacro input (expand it
            first: ``xacro robot.urdf.xacro > robot.urdf``), a missing link, a default that is
            ambiguous (several roots; no or several leaves: the message lists them), no chain between
            the links, a ``<mimic>`` joint whose master joint is missing, is itself a mimic
            joint or has multiplier 0, or an unsupported joint type (floating, planar); invalid
            collision geometry (a negative, NaN or infinite size, a zero scale: the message names
            the link); an unreadable or malformed SRDF.

        Notes
        -----
        ``<mimic>`` joints (coupled joints) are supported: a chain joint that mimics joint J
        moves by ``multiplier * q_J + offset``; J is one coordinate of the robot (named J, in
        ``joint_names``) whether it lies on the chain or not, and its limits are J's own
        intersected with each mimic joint's limits mapped back. ``robot.couplings`` lists,
        per link, the coordinate it follows (see ``Robot.couplings``).

        Warns
        -----
        ModelWarning
            A joint with lower == upper (kept as a joint its limits hold still), link
            inertias unusable for dynamics (the robot serves kinematics and IK; its dynamics
            raise MissingDataError naming the link), or STL meshes replaced by bounding shapes.
        """
        if isinstance(path_or_xml, os.PathLike):
            path_or_xml = os.fspath(path_or_xml)
        if not isinstance(path_or_xml, str):
            raise TypeError(f"URDF: expected a path or XML text (str or os.PathLike), got {type(path_or_xml).__name__}")
        for role, name in (("base_link", base_link), ("tip_link", tip_link)):
            if name is not None and not isinstance(name, str):
                raise TypeError(f"URDF {role}: expected a link name (str) or None, got {type(name).__name__}")
        if isinstance(srdf, os.PathLike):
            srdf = os.fspath(srdf)
        if srdf is not None and not isinstance(srdf, str):
            raise TypeError(f"SRDF: expected a path or XML text (str or os.PathLike) or None, got {type(srdf).__name__}")
        return cls(_CoreRobot.from_urdf(path_or_xml, base_link, tip_link, srdf))

    @classmethod
    def from_file(cls, path: PathOrStr) -> "Robot":
        """Robot from a directik model file (JSON; schema in README "Model-file format"; the
        C++ loader `directik::Robot::from_file`).

        Raises
        ------
        InvalidArgumentError
            Unreadable file, malformed JSON or a schema violation (the message names the key).
        """
        return cls(_CoreRobot.from_file(os.fspath(path)))
