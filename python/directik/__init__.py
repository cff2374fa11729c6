"""directik: inverse kinematics for any serial robot by search over joint vectors (the
source's direct searches, and by default exact per-joint minimisation with a damped Gauss-Newton
step on the scalar error), with the classical analytic rate-level solutions beside it.

A `Robot` (one representation, loaded from modified/standard DH, a URDF chain or
a model file) gives forward kinematics, the geometric Jacobian and J̇·q̇. See README.md
for the conventions (metres, radians, Craig's modified DH, poses as 4x4 arrays).

Thread safety: a Robot is immutable and may be shared by threads.
"""

from importlib.metadata import PackageNotFoundError, version as _version

from ._core import (
    Box,
    Capsule,
    Cylinder,
    DHConvention,
    DHRow,
    Inertia,
    HalfSpace,
    InvalidArgumentError,
    JointType,
    Link,
    MissingDataError,
    ModelWarning,
    Scene,
    SingularJacobianError,
    Sphere,
    Task,
    bounding_shape,
    shape_distance,
)
from .robot import Robot
from . import robots
from . import rates
from . import collision
from .batch import BatchResult, PathResult, solve_batch, solve_path
from .reach import ReachabilityMap, reachability_map
from .pose import ROTATION_TOLERANCE, orthonormalize, pose
from .solver import (Decision, ErrorFunction, JointScaling, Objective, Pattern, SearchStep, SolveResult, Solver,
                     SolverOptions, Status, Strategy, solve)
from .solve_all import solve_all


try:
    __version__ = _version("directik")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0+unknown"

__all__ = [
    "BatchResult",
    "Box",
    "Capsule",
    "Cylinder",
    "HalfSpace",
    "Scene",
    "Sphere",
    "shape_distance",
    "bounding_shape",
    "ReachabilityMap",
    "reachability_map",
    "PathResult",
    "solve_batch",
    "solve_path",
    "DHConvention",
    "DHRow",
    "Decision",
    "ErrorFunction",
    "Inertia",
    "InvalidArgumentError",
    "JointScaling",
    "JointType",
    "Link",
    "MissingDataError",
    "ModelWarning",
    "Objective",
    "Pattern",
    "SearchStep",
    "ROTATION_TOLERANCE",
    "Robot",
    "SingularJacobianError",
    "SolveResult",
    "Solver",
    "SolverOptions",
    "Status",
    "Strategy",
    "Task",
    "orthonormalize",
    "pose",
    "rates",
    "robots",
    "solve",
    "solve_all",
]
