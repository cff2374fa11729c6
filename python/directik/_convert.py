"""The one conversion of array arguments on the Python side, with the acceptance rule of the
compiled bindings: real numbers only (int, unsigned or float arrays, and lists of such numbers).
numpy's ``np.asarray(value, dtype=float)`` would drop the imaginary part of complex input (with
only a ComplexWarning), read bool as 0/1 and parse strings; these are refused instead."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._core import InvalidArgumentError


def real_array(value: Any, what: str, expected: str = "an array of real numbers",
               error: type = InvalidArgumentError) -> np.ndarray:
    """`value` as a float64 array; `error` (InvalidArgumentError by default) "<what>: expected
    <expected>, got ..." for anything that is not real numbers."""
    try:
        a = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged lists
        raise error(f"{what}: expected {expected}, got {type(value).__name__} ({exc})") from exc
    if a.dtype.kind not in "fiu":
        raise error(f"{what}: expected {expected}, got {type(value).__name__} (numpy dtype {a.dtype})")
    return a.astype(float, copy=False)
