"""The directik model file: JSON describing a robot by its DH table (see README,
"Model-file format"). Parsed and validated by the C++ `directik::read_model_file`
(<directik/model_file.hpp>), the one implementation C++ and Python share;
`Robot.from_file` loads it into a robot."""

from __future__ import annotations

import os
from typing import Union

from ._core import DHConvention, ModelFile
from ._core import read_model_file as _read_model_file

__all__ = ["ModelFile", "read_model_file"]


def read_model_file(path: Union[str, "os.PathLike[str]"]) -> tuple:
    """Read and validate a model file; returns (convention, loader kwargs).

    convention is "modified" or "standard"; the kwargs (rows as (a, alpha, d, theta_offset,
    "R"|"P") tuples, lower, upper, base, tool, name, gravity, inertias; None where the file
    leaves a key out) are those of `Robot.from_modified_dh` / `from_standard_dh`. A file with
    coupled (mimic) joints ("couplings") has no such loader call: `Robot.from_file` loads it, and
    this function refuses it.

    Raises
    ------
    InvalidArgumentError
        Unreadable file, malformed JSON or a schema violation (the message names the key).
    """
    f = _read_model_file(os.fspath(path))
    if f.couplings is not None:
        from ._core import InvalidArgumentError

        raise InvalidArgumentError(f"model file {os.fspath(path)!r}: expected no 'couplings' (the DH loaders take "
                                   f"no coupled joints), got {len(f.couplings)}; load it with Robot.from_file")
    rows = [(r.a, r.alpha, r.d, r.theta_offset, "R" if r.type.name == "Revolute" else "P") for r in f.rows]
    convention = "standard" if f.convention == DHConvention.Standard else "modified"
    kwargs = dict(rows=rows, lower=f.lower, upper=f.upper, base=f.base, tool=f.tool, name=f.name,
                  gravity=f.gravity, inertias=f.inertias)
    return convention, kwargs
