"""URDF loader: the serial chain between two links, in the one model representation.

Each moving URDF joint (revolute, continuous, prismatic) becomes one `Link` whose fixed
transform is (everything since the previous joint) · origin · R_axis, where R_axis turns
local z onto the joint axis, so the joint moves about/along z as the model requires.
Fixed joints fold into the neighbouring transforms and their links' inertials merge into
the moving body they are rigidly attached to.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from typing import Optional

import numpy as np

from ._core import Inertia, InvalidArgumentError, JointType, Link

_MOVING = {"revolute": JointType.Revolute, "continuous": JointType.Revolute, "prismatic": JointType.Prismatic}


def _floats(text: Optional[str], count: int, where: str, default: Optional[list] = None) -> np.ndarray:
    if text is None:
        if default is None:
            raise InvalidArgumentError(f"{where}: expected {count} numbers, got nothing")
        return np.array(default, dtype=float)
    try:
        values = [float(v) for v in text.split()]
    except ValueError as exc:
        raise InvalidArgumentError(f"{where}: expected {count} numbers, got {text!r}") from exc
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise InvalidArgumentError(f"{where}: expected {count} finite numbers, got {text!r}")
    return np.array(values)


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def _origin(elem: Optional[ET.Element], where: str) -> np.ndarray:
    T = np.eye(4)
    if elem is None:
        return T
    T[:3, 3] = _floats(elem.get("xyz"), 3, f"{where} origin xyz", [0, 0, 0])
    T[:3, :3] = _rpy(*_floats(elem.get("rpy"), 3, f"{where} origin rpy", [0, 0, 0]))
    return T


def _z_to_axis(axis: np.ndarray) -> np.ndarray:
    """Homogeneous rotation R with R @ e_z = axis (unit)."""
    z = np.array([0.0, 0.0, 1.0])
    c = float(z @ axis)
    T = np.eye(4)
    if c > 1.0 - 1e-15:
        return T
    if c < -1.0 + 1e-15:
        T[:3, :3] = np.diag([1.0, -1.0, -1.0])
        return T
    k = np.cross(z, axis)
    s = np.linalg.norm(k)
    k /= s
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    T[:3, :3] = np.eye(3) + s * K + (1 - c) * (K @ K)
    return T


def _inv(T: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


def _link_inertial(link: ET.Element, where: str):
    """(mass, com (3,), inertia about com (3, 3)) in the link frame, or None."""
    inertial = link.find("inertial")
    if inertial is None:
        return None
    mass_e = inertial.find("mass")
    mass = float(_floats(mass_e.get("value") if mass_e is not None else None, 1, f"{where} mass")[0])
    T = _origin(inertial.find("origin"), f"{where} inertial")
    ie = inertial.find("inertia")
    names = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    vals = [0.0] * 6
    if ie is not None:
        vals = [float(_floats(ie.get(k, "0"), 1, f"{where} inertia {k}")[0]) for k in names]
    ixx, ixy, ixz, iyy, iyz, izz = vals
    I_local = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    R = T[:3, :3]
    return mass, T[:3, 3].copy(), R @ I_local @ R.T


def _move(body, T: np.ndarray):
    """Express (mass, com, inertia) given in frame B in frame A, with T = A_T_B."""
    mass, com, inertia = body
    R = T[:3, :3]
    return mass, R @ com + T[:3, 3], R @ inertia @ R.T


def _merge(a, b):
    """Combine two rigid bodies given in the same frame (parallel-axis theorem)."""
    (ma, ca, Ia), (mb, cb, Ib) = a, b
    m = ma + mb
    if m <= 0.0:
        return 0.0, np.zeros(3), Ia + Ib
    c = (ma * ca + mb * cb) / m
    out = np.zeros((3, 3))
    for mk, ck, Ik in ((ma, ca, Ia), (mb, cb, Ib)):
        d = ck - c
        out += Ik + mk * (float(d @ d) * np.eye(3) - np.outer(d, d))
    return m, c, out


def _parse(path_or_xml) -> ET.Element:
    text = None
    if isinstance(path_or_xml, (str, os.PathLike)) and not str(path_or_xml).lstrip().startswith("<"):
        try:
            with open(path_or_xml, encoding="utf-8") as f:
                text = f.read()
        except OSError as exc:
            raise InvalidArgumentError(f"URDF: expected a readable file or XML text, got {path_or_xml!r} ({exc})") from exc
    else:
        text = str(path_or_xml)
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise InvalidArgumentError(f"URDF: expected well-formed XML, got a parse error: {exc}") from exc
    if root.tag != "robot":
        raise InvalidArgumentError(f"URDF: expected root element <robot>, got <{root.tag}>")
    return root


def chain_from_urdf(path_or_xml, base_link: str, tip_link: str) -> dict:
    """Keyword arguments for `Model(...)` describing the chain base_link -> tip_link."""
    root = _parse(path_or_xml)
    links = {e.get("name"): e for e in root.findall("link")}
    for name in (base_link, tip_link):
        if name not in links:
            raise InvalidArgumentError(f"URDF: expected a link named {name!r}, got links {sorted(links)}")
    joint_to_child = {}
    for j in root.findall("joint"):
        parent, child = j.find("parent"), j.find("child")
        if parent is None or child is None:
            raise InvalidArgumentError(f"URDF joint {j.get('name')!r}: expected <parent> and <child>, got neither or one")
        child_name = child.get("link")
        for role, link_name in (("parent", parent.get("link")), ("child", child_name)):
            if link_name not in links:
                raise InvalidArgumentError(
                    f"URDF joint {j.get('name')!r}: expected its {role} to name a <link>, got {link_name!r}"
                )
        if child_name in joint_to_child:
            raise InvalidArgumentError(f"URDF: link {child_name!r} expected one parent joint, got two (not a tree)")
        joint_to_child[child_name] = j

    path = []
    link = tip_link
    while link != base_link:
        if len(path) > len(joint_to_child):
            raise InvalidArgumentError(f"URDF: expected a tree of links, got a cycle of joints through {link!r}")
        j = joint_to_child.get(link)
        if j is None:
            raise InvalidArgumentError(
                f"URDF: expected {tip_link!r} to be a descendant of {base_link!r}, got no serial chain between them"
            )
        path.append(j)
        link = j.find("parent").get("link")
    path.reverse()

    out_links, lower, upper, bodies = [], [], [], []
    T_acc = np.eye(4)  # current moving frame (or base) _T_ current URDF link frame
    any_inertial = False
    for j in path:
        name, kind = j.get("name"), j.get("type")
        where = f"URDF joint {name!r}"
        T_origin = _origin(j.find("origin"), where)
        child = links[j.find("child").get("link")]
        if kind == "fixed":
            T_acc = T_acc @ T_origin
        elif kind in _MOVING:
            axis = _floats((j.find("axis").get("xyz") if j.find("axis") is not None else None), 3, f"{where} axis", [1, 0, 0])
            norm = float(np.linalg.norm(axis))
            if norm < 1e-12:
                raise InvalidArgumentError(f"{where} axis: expected a non-zero vector, got {axis.tolist()}")
            R_axis = _z_to_axis(axis / norm)
            out_links.append(Link(T_acc @ T_origin @ R_axis, _MOVING[kind], name))
            limit = j.find("limit")
            if kind == "continuous" or limit is None:
                lower.append(-math.inf)
                upper.append(math.inf)
            else:
                lower.append(float(_floats(limit.get("lower", "0"), 1, f"{where} limit lower")[0]))
                upper.append(float(_floats(limit.get("upper", "0"), 1, f"{where} limit upper")[0]))
            T_acc = _inv(R_axis)
            bodies.append((0.0, np.zeros(3), np.zeros((3, 3))))
        else:
            raise InvalidArgumentError(
                f"{where}: expected joint type revolute, continuous, prismatic or fixed, got {kind!r}"
            )
        inertial = _link_inertial(child, f"URDF link {child.get('name')!r}")
        if inertial is not None and bodies:
            any_inertial = True
            bodies[-1] = _merge(bodies[-1], _move(inertial, T_acc))

    inertias = [Inertia(m, c, I) for (m, c, I) in bodies] if any_inertial else None
    return dict(
        links=out_links,
        lower=np.array(lower),
        upper=np.array(upper),
        base=None,
        tool=T_acc,
        gravity=None,
        inertias=inertias,
        name=root.get("name", "robot"),
    )
