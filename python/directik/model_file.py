"""The directik model file: JSON describing a robot by its DH table (see README,
"Model-file format"). `read_model_file` validates it and returns loader arguments."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from ._core import Inertia, InvalidArgumentError

CONVENTIONS = {"craig_modified_dh": "modified", "modified": "modified", "standard_dh": "standard", "standard": "standard"}


def _require(obj: dict, key: str, where: str) -> Any:
    if not isinstance(obj, dict) or key not in obj:
        got = sorted(obj) if isinstance(obj, dict) else type(obj).__name__
        raise InvalidArgumentError(f"{where}: expected key {key!r}, got {got}")
    return obj[key]


def _array(value: Any, shape: tuple, where: str) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError(f"{where}: expected numbers of shape {shape}, got {value!r}") from exc
    if a.shape != shape:
        raise InvalidArgumentError(f"{where}: expected shape {shape}, got {a.shape}")
    return a


def parse_model(data: Any, source: str = "model file") -> dict:
    """Validate a decoded model-file object; return (convention, loader kwargs)."""
    if not isinstance(data, dict):
        raise InvalidArgumentError(f"{source}: expected a JSON object at top level, got {type(data).__name__}")
    convention = data.get("convention", "craig_modified_dh")
    if convention not in CONVENTIONS:
        raise InvalidArgumentError(f"{source} 'convention': expected one of {sorted(CONVENTIONS)}, got {convention!r}")
    dh = _require(data, "dh", source)
    if not isinstance(dh, list) or not dh:
        raise InvalidArgumentError(f"{source} 'dh': expected a non-empty list of rows, got {dh!r}")
    rows = []
    for i, row in enumerate(dh):
        where = f"{source} dh[{i}]"
        vals = [_require(row, k, where) for k in ("a", "alpha", "d", "theta_offset")]
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in vals):
            raise InvalidArgumentError(f"{where}: expected finite numbers for a, alpha, d, theta_offset, got {vals}")
        rows.append((*vals, row.get("type", "R")))
    n = len(rows)
    limits = data.get("joint_limits")
    lower = upper = None
    if limits is not None:
        lower = _array(_require(limits, "lower", f"{source} 'joint_limits'"), (n,), f"{source} joint_limits.lower")
        upper = _array(_require(limits, "upper", f"{source} 'joint_limits'"), (n,), f"{source} joint_limits.upper")
    base = _array(data["base_transform"], (4, 4), f"{source} base_transform") if "base_transform" in data else None
    tool = _array(data["tool_transform"], (4, 4), f"{source} tool_transform") if "tool_transform" in data else None
    gravity = _array(data["gravity"], (3,), f"{source} gravity") if "gravity" in data else None
    inertias = None
    if data.get("inertial") is not None:
        inertial = data["inertial"]
        if not isinstance(inertial, list) or len(inertial) != n:
            got = len(inertial) if isinstance(inertial, list) else type(inertial).__name__
            raise InvalidArgumentError(f"{source} 'inertial': expected a list of {n} entries, got {got}")
        inertias = []
        for i, e in enumerate(inertial):
            where = f"{source} inertial[{i}]"
            mass = _array(_require(e, "mass", where), (), f"{where}.mass")
            com = _array(_require(e, "com", where), (3,), f"{where}.com")
            inertia = _array(_require(e, "inertia_com", where), (3, 3), f"{where}.inertia_com")
            inertias.append(Inertia(float(mass), com, inertia))
    kwargs = dict(rows=rows, lower=lower, upper=upper, base=base, tool=tool,
                  name=str(data.get("key") or data.get("name") or "robot"), gravity=gravity, inertias=inertias)
    return CONVENTIONS[convention], kwargs


def read_model_file(path) -> tuple:
    """Read and validate a model file; returns (convention, loader kwargs)."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except OSError as exc:
        raise InvalidArgumentError(f"model file: expected a readable file, got {str(path)!r} ({exc})") from exc
    except json.JSONDecodeError as exc:
        raise InvalidArgumentError(f"model file {str(path)!r}: expected valid JSON, got {exc}") from exc
    return parse_model(data, f"model file {str(path)!r}")
